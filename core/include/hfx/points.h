// Streaming F and s[] at many points: points read from a file (text, raw little-endian
// f64/f32, or .npy), evaluated in batches on every core, results written in the input's
// order with bounded memory. Values equal the scalar reference evaluator's bit for bit; a
// point whose batch result is flagged or not finite is evaluated again by the scalar
// evaluator, so its line (value or runtime error) is exactly the scalar evaluator's.
//
//   hfx::PointsRequest req;
//   req.tape = tape;                                // compiled object
//   req.object_name = "my_model";                   // for messages
//   req.input_name = "pts.txt";
//   hfx::PointsStats st = hfx::eval_points(req, in, out);   // throws hfx::PointsError
#pragma once
#include <cstddef>
#include <cstdio>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hfx/progress.h"
#include "hfx/tape.h"

namespace hfx {

// text: one point a line (numbers separated by blanks or commas, `#` comments, blank lines
// skipped); output lines `F s1 .. sk` with 17 significant digits, or `error: message`.
// f64 / f32: raw little-endian, x_dim values a point in; 1 + s_dim values a point out.
// npy: a NumPy .npy file, shape (n, x_dim) of <f8 or <f4 in; (n, 1 + s_dim) of <f8 out.
enum class PointsFormat { Text, F64, F32, Npy };

// "text", "f64", "f32", "npy".
const char* points_format_name(PointsFormat format);
// The format of a name above; false for anything else.
bool parse_points_format(std::string_view name, PointsFormat& format);

// Malformed input (with the input's name and line or point), an unreadable input or an
// unwritable output. The results of every point before the bad one have been written.
class PointsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PointsStats {
  size_t points = 0;  // evaluated
  size_t errors = 0;  // with a runtime error
};

struct PointsRequest {
  std::shared_ptr<const Tape> tape;
  std::vector<double> s_init;  // s[] at the start of every point (s_dim values; empty: zeros)
  std::string object_name;     // named in messages
  std::string input_name;      // named in messages ("<stdin>", a path)
  PointsFormat input = PointsFormat::Text;
  PointsFormat output = PointsFormat::Text;
  int threads = 0;  // 0: every core
  // Binary outputs have no room for a message: a point with a runtime error is written as
  // F = -inf, s = 0, and its message goes here, in the points' order (0-based index).
  std::function<void(size_t point, const std::string& message)> on_point_error;
  // The cancel flag (e.g. a TimeLimit's), checked before each chunk: eval_points then throws
  // Cancelled, the results of the chunks before it written.
  Progress progress;
  // Updated after each chunk is written, so that a caller knows how far a stopped run got.
  PointsStats* written = nullptr;
};

// Reads points from `in` until its end, writes results to `out`. An npy output whose
// number of points is not known in advance (a text input, an input that is not a regular
// file) needs a seekable `out`: its header is written again at the end. Throws PointsError.
PointsStats eval_points(const PointsRequest& request, std::FILE* in, std::FILE* out);

// Text numbers, the protocol of the text format (also for command-line lists).
// A whole token as one finite number, exactly as strtod reads it (decimal or hex, a
// leading sign); false for anything else, an infinity, NaN or more than 512 characters.
bool parse_finite_number(std::string_view token, double& out);
// printf("%.17g", v) into `buf`, which has kFormatG17Room bytes (the text is at most 24 of
// them; the rest is scratch); not terminated. Returns the end.
inline constexpr int kFormatG17Room = 48;
char* format_g17(double v, char* buf);

}  // namespace hfx
