// eval_points: a pipeline of three stages on a task arena — read a chunk of whole lines
// (or whole binary points) in order; parse, evaluate in batches and format it, chunks in
// parallel; write the chunks in order. A few chunks are in flight at a time, so memory
// stays bounded whatever the input's length.
#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_pipeline.h>

#include <algorithm>
#include <oneapi/tbb/task_arena.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>

#include "hfx/batch.h"
#include "hfx/eval.h"
#include "hfx/points.h"
#include "npy_header.h"

namespace hfx {

const char* points_format_name(PointsFormat format) {
  switch (format) {
    case PointsFormat::Text: return "text";
    case PointsFormat::F64: return "f64";
    case PointsFormat::F32: return "f32";
    case PointsFormat::Npy: return "npy";
  }
  return "?";
}

bool parse_points_format(std::string_view name, PointsFormat& format) {
  for (PointsFormat f : {PointsFormat::Text, PointsFormat::F64, PointsFormat::F32, PointsFormat::Npy})
    if (name == points_format_name(f)) {
      format = f;
      return true;
    }
  return false;
}

namespace {

constexpr size_t kTextChunkBytes = 256 * 1024;
// A line of a points file holds one point, a few numbers: a line longer than this is no
// points file (/dev/zero, a binary file read as text) and is refused before it fills memory.
constexpr size_t kMaxLineBytes = size_t{1} << 20;
constexpr size_t kBinaryChunkPoints = 8192;

struct Chunk {
  std::string in;  // whole lines, or whole points of binary values
  std::vector<std::vector<double>> x;  // x[i]: coordinate i+1 of the chunk's points
  size_t points = 0;
  long lines = 0;  // text: lines in the chunk
  std::string out;
  size_t errors = 0;
  std::vector<std::pair<size_t, std::string>> point_errors;  // binary output: (row in chunk, message)
  // Malformed input: the chunk's results stop before it.
  bool failed = false;
  size_t fail_at = 0;  // text: line in the chunk (1-based); binary: row in the chunk
  std::string fail_message;
};

// What a thread evaluates with.
struct Worker {
  BatchEvaluator<double> batch;
  ScalarEvaluator scalar;
  std::vector<double> f;
  std::vector<std::vector<double>> s;
  std::vector<int32_t> err;
  std::vector<const double*> x_ptr, s_in_ptr;
  std::vector<double*> s_ptr;
  std::vector<std::vector<double>> s_in;  // s_init repeated (batches with s[] start values)
  std::vector<double> point, s_point;
  explicit Worker(const std::shared_ptr<const Tape>& tape) : batch(tape), scalar(tape) {}
};

// Character classes of the text format: blanks and commas separate numbers, `#` starts a
// comment, a newline ends the line; everything else belongs to a number.
enum : uint8_t { kNumber = 0, kSeparator = 1, kComment = 2, kEndOfLine = 3 };
constexpr std::array<uint8_t, 256> kClass = [] {
  std::array<uint8_t, 256> t{};
  for (char ch : {' ', '\t', ',', '\r', '\v', '\f'}) t[static_cast<uint8_t>(ch)] = kSeparator;
  t['#'] = kComment;
  t['\n'] = kEndOfLine;
  return t;
}();

// Parses the chunk's lines into c.x in one pass; stops at the first malformed line.
void parse_text(Chunk& c, int x_dim, const std::string& object_name) {
  for (auto& v : c.x) v.clear();
  std::vector<double> row(static_cast<size_t>(x_dim));
  const char* p = c.in.data();
  const char* const end = p + c.in.size();
  auto cls = [](char ch) { return kClass[static_cast<uint8_t>(ch)]; };
  while (p < end) {
    ++c.lines;
    size_t count = 0;
    const char* q = p;
    while (true) {
      while (q < end && cls(*q) == kSeparator) ++q;
      if (q >= end || cls(*q) == kEndOfLine) break;
      if (cls(*q) == kComment) {
        const void* nl = std::memchr(q, '\n', static_cast<size_t>(end - q));
        q = nl ? static_cast<const char*>(nl) : end;
        break;
      }
      const char* t = q;
      while (q < end && cls(*q) == kNumber) ++q;
      const size_t len = static_cast<size_t>(q - t);
      // from_chars takes the usual tokens whole; the rest (a '+', hex, out of range, too
      // long, not a number) goes to parse_finite_number, which decides as strtod.
      double v;
      const auto r = std::from_chars(t, q, v);
      const bool fast = len <= 512 && *t != '+' && r.ec == std::errc() && r.ptr == q && std::isfinite(v);
      if (!fast && !parse_finite_number(std::string_view(t, len), v)) {
        c.failed = true;
        c.fail_at = static_cast<size_t>(c.lines);
        c.fail_message = "'" + std::string(t, std::min<size_t>(len, 40)) + "' is not a finite number";
        return;
      }
      if (count < row.size()) row[count] = v;
      ++count;
    }
    if (count != 0) {
      if (count != row.size()) {
        c.failed = true;
        c.fail_at = static_cast<size_t>(c.lines);
        c.fail_message = std::to_string(count) + " numbers but object '" + object_name + "' has x[" +
                         std::to_string(x_dim) + "]; write one point per line";
        return;
      }
      for (int i = 0; i < x_dim; ++i) c.x[i].push_back(row[i]);
      ++c.points;
    }
    p = q < end ? q + 1 : end;  // q is at the newline or the end
  }
}

template <class T>
T load_le(const char* p) {
  using U = std::conditional_t<sizeof(T) == 8, uint64_t, uint32_t>;
  U u;
  std::memcpy(&u, p, sizeof u);
  if constexpr (std::endian::native == std::endian::big) {
    U r = 0;
    for (size_t i = 0; i < sizeof u; ++i) r = (r << 8) | ((u >> (8 * i)) & 0xff);
    u = r;
  }
  return std::bit_cast<T>(u);
}

template <class T>
char* store_le(char* p, T v) {
  using U = std::conditional_t<sizeof(T) == 8, uint64_t, uint32_t>;
  U u = std::bit_cast<U>(v);
  if constexpr (std::endian::native == std::endian::big) {
    U r = 0;
    for (size_t i = 0; i < sizeof u; ++i) r = (r << 8) | ((u >> (8 * i)) & 0xff);
    u = r;
  }
  std::memcpy(p, &u, sizeof u);
  return p + sizeof u;
}

// One coordinate of every point into its column; whether they all are finite. (Branch-free,
// so that it vectorises.)
template <class V>
bool column(const char* p, size_t n, size_t stride, double* out) {
  int bad = 0;
  for (size_t k = 0; k < n; ++k) {
    const double v = double(load_le<V>(p + k * stride));
    out[k] = v;
    bad |= !(std::fabs(v) <= std::numeric_limits<double>::max());
  }
  return !bad;
}

// Converts the chunk's binary points (value_bytes each value) into c.x; the first
// coordinate that is not finite stops it.
void parse_binary(Chunk& c, int x_dim, int value_bytes) {
  const size_t point_bytes = static_cast<size_t>(x_dim) * static_cast<size_t>(value_bytes);
  const size_t n = c.in.size() / point_bytes;
  bool finite = true;
  for (int i = 0; i < x_dim; ++i) {
    c.x[i].resize(n);
    const char* p = c.in.data() + size_t(i) * size_t(value_bytes);
    finite &= value_bytes == 8 ? column<double>(p, n, point_bytes, c.x[i].data())
                               : column<float>(p, n, point_bytes, c.x[i].data());
  }
  c.points = n;
  if (finite) return;
  for (size_t k = 0; k < n; ++k)  // the first bad coordinate, in the file's order
    for (int i = 0; i < x_dim; ++i) {
      const double v = c.x[i][k];
      if (std::isfinite(v)) continue;
      c.failed = true;
      c.fail_at = k;
      c.fail_message = "x[" + std::to_string(i + 1) + "] is " + (std::isnan(v) ? "NaN" : "infinite") +
                       "; every coordinate must be a finite number";
      c.points = k;
      for (auto& col : c.x) col.resize(k);
      return;
    }
}

struct Stream {
  const PointsRequest& req;
  const Tape& tape;
  int x_dim, s_dim;
  int out_bytes = 0;  // binary output: bytes per value
  tbb::enumerable_thread_specific<Worker> workers;

  Stream(const PointsRequest& r)
      : req(r), tape(*r.tape), x_dim(r.tape->x_dim), s_dim(r.tape->s_dim), workers([&r] { return Worker(r.tape); }) {}

  // Evaluates and formats the chunk's points.
  void evaluate(Chunk& c) {
    Worker& w = workers.local();
    const size_t n = c.points;
    const size_t sd = static_cast<size_t>(s_dim);
    w.f.resize(n);
    w.err.resize(n);
    w.s.resize(sd);
    w.s_ptr.resize(sd);
    for (size_t i = 0; i < sd; ++i) w.s[i].resize(n), w.s_ptr[i] = w.s[i].data();
    w.x_ptr.resize(static_cast<size_t>(x_dim));
    for (int i = 0; i < x_dim; ++i) w.x_ptr[i] = c.x[i].data();
    const double* const* s_in = nullptr;
    if (!req.s_init.empty()) {
      w.s_in.resize(sd);
      w.s_in_ptr.resize(sd);
      for (size_t i = 0; i < sd; ++i) {
        if (w.s_in[i].size() < n) w.s_in[i].assign(n, req.s_init[i]);
        w.s_in_ptr[i] = w.s_in[i].data();
      }
      s_in = w.s_in_ptr.data();
    }
    // In steps, the cancel flag checked between them: a slow model's chunk stops soon too.
    constexpr size_t kStep = BatchEvaluator<double>::kLanes;
    std::vector<const double*> xs(static_cast<size_t>(x_dim)), sins(s_in ? sd : 0);
    std::vector<double*> ss(sd);
    for (size_t lo = 0; lo < n; lo += kStep) {
      req.progress.check();
      const size_t m = std::min(kStep, n - lo);
      for (int i = 0; i < x_dim; ++i) xs[i] = w.x_ptr[i] + lo;
      for (size_t i = 0; i < sd; ++i) ss[i] = w.s_ptr[i] + lo;
      for (size_t i = 0; i < sins.size(); ++i) sins[i] = s_in[i] + lo;
      w.batch.eval(m, xs.data(), s_in ? sins.data() : nullptr, w.f.data() + lo, sd ? ss.data() : nullptr,
                   w.err.data() + lo);
    }

    const size_t per_point = out_bytes ? (1 + sd) * static_cast<size_t>(out_bytes) : (1 + sd) * 26 + 1;
    c.out.resize(n * per_point + kFormatG17Room);  // room for format_g17's scratch after the last value
    char* o = c.out.data();
    if (out_bytes && all_fine(w, n)) {  // binary and nothing for the scalar evaluator: values only
      if (out_bytes == 8 && sd == 0 && std::endian::native == std::endian::little) {
        std::memcpy(o, w.f.data(), n * sizeof(double));
        o += n * sizeof(double);
      } else {
        for (size_t k = 0; k < n; ++k) {
          o = put(o, w.f[k], true);
          for (size_t i = 0; i < sd; ++i) o = put(o, w.s[i][k], false);
        }
      }
      c.out.resize(static_cast<size_t>(o - c.out.data()));
      return;
    }
    w.point.resize(static_cast<size_t>(x_dim));
    w.s_point.resize(sd);
    for (size_t k = 0; k < n; ++k) {
      bool fine = w.err[k] == kBatchOk && std::isfinite(w.f[k]);
      for (size_t i = 0; fine && i < sd; ++i) fine = std::isfinite(w.s[i][k]);
      if (fine) {
        o = put(o, w.f[k], true);
        for (size_t i = 0; i < sd; ++i) o = put(o, w.s[i][k], false);
        if (!out_bytes) *o++ = '\n';
        continue;
      }
      // Flagged or not finite: the scalar reference decides what this point gives.
      for (int i = 0; i < x_dim; ++i) w.point[i] = c.x[i][k];
      double f = 0;
      RuntimeError e;
      const double* s0 = req.s_init.empty() ? nullptr : req.s_init.data();
      if (w.scalar.eval(w.point.data(), s0, &f, sd ? w.s_point.data() : nullptr, &e)) {
        o = put_exact(o, f, true);
        for (size_t i = 0; i < sd; ++i) o = put_exact(o, w.s_point[i], false);
        if (!out_bytes) *o++ = '\n';
        continue;
      }
      ++c.errors;
      std::string text = runtime_error_text(tape, e.message, e.loc);
      if (out_bytes) {
        o = put(o, -INFINITY, true);
        for (size_t i = 0; i < sd; ++i) o = put(o, 0.0, false);
        c.point_errors.emplace_back(k, std::move(text));
      } else {
        std::string line = "error: " + text + "\n";
        const size_t at = static_cast<size_t>(o - c.out.data());
        c.out.resize(c.out.size() + line.size());  // an error line may be longer than a value line
        o = c.out.data() + at;
        std::memcpy(o, line.data(), line.size());
        o += line.size();
      }
    }
    c.out.resize(static_cast<size_t>(o - c.out.data()));
  }

  // No point flagged, every value finite (branch-free passes that vectorise).
  bool all_fine(const Worker& w, size_t n) const {
    int bad = 0;
    constexpr double kMax = std::numeric_limits<double>::max();
    for (size_t k = 0; k < n; ++k) bad |= (w.err[k] != kBatchOk) | !(std::fabs(w.f[k]) <= kMax);
    for (size_t i = 0; i < static_cast<size_t>(s_dim); ++i)
      for (size_t k = 0; k < n; ++k) bad |= !(std::fabs(w.s[i][k]) <= kMax);
    return !bad;
  }

  char* put(char* o, double v, bool first) {
    if (out_bytes == 8) return store_le<double>(o, v);
    if (out_bytes == 4) return store_le<float>(o, static_cast<float>(v));
    if (!first) *o++ = ' ';
    return format_g17(v, o);
  }
  // A value from the scalar path, which may be infinite or NaN: printed by printf itself.
  char* put_exact(char* o, double v, bool first) {
    if (out_bytes || std::isfinite(v)) return put(o, v, first);
    char buf[40];
    int len = std::snprintf(buf, sizeof buf, first ? "%.17g" : " %.17g", v);
    std::memcpy(o, buf, static_cast<size_t>(len));
    return o + len;
  }
};

std::string reason() { return std::strerror(errno); }

// The input's value size and, where known, its number of points (npy: from its header,
// which is read here; raw binary from a file: from the file's size).
struct InputShape {
  int value_bytes = 0;  // 0: text
  bool count_known = false;
  uint64_t count = 0;
};

InputShape read_input_shape(const PointsRequest& req, std::FILE* in, int x_dim) {
  InputShape shape;
  const std::string& name = req.input_name;
  if (req.input == PointsFormat::Npy) {
    npy::Header h;
    std::string bad = npy::read_header(in, h);
    if (!bad.empty()) throw PointsError("points file '" + name + "' " + bad);
    if (h.cols != static_cast<uint64_t>(x_dim))
      throw PointsError("points file '" + name + "' is an array (" + std::to_string(h.rows) + ", " +
                        std::to_string(h.cols) + ") but the object '" + req.object_name + "' has x[" +
                        std::to_string(x_dim) + "]: give an array (n, " + std::to_string(x_dim) + ")");
    shape.value_bytes = h.value_bytes;
    shape.count_known = true;
    shape.count = h.rows;
  } else if (req.input != PointsFormat::Text) {
    shape.value_bytes = req.input == PointsFormat::F64 ? 8 : 4;
    struct stat sb;
    long pos = std::ftell(in);
    if (fstat(fileno(in), &sb) == 0 && S_ISREG(sb.st_mode) && pos >= 0) {
      shape.count_known = true;
      shape.count = (static_cast<uint64_t>(sb.st_size) - static_cast<uint64_t>(pos)) /
                    (static_cast<uint64_t>(x_dim) * shape.value_bytes);
    }
  }
  return shape;
}

// An npy output starts with its header. Without the count it is written again at the end,
// from the position returned (-1: the header is final).
long start_npy_output(const PointsRequest& req, std::FILE* out, const InputShape& shape, size_t cols) {
  long header_pos = -1;
  if (!shape.count_known) {
    header_pos = std::ftell(out);
    if (header_pos < 0 || std::fseek(out, header_pos, SEEK_SET) != 0)
      throw PointsError("an .npy output of " + std::string(req.input == PointsFormat::Text ? "text points" : "a stream") +
                        " must go to a file (its header holds the number of points, known only at the end): "
                        "write to a file, or give binary points from a file");
  }
  std::string h = npy::header_bytes({8, shape.count, cols});
  if (std::fwrite(h.data(), 1, h.size(), out) != h.size()) throw PointsError("cannot write the results: " + reason());
  return header_pos;
}

// The pipeline's first stage: chunks of whole lines or whole points, in order, with their
// buffers recycled from the pool the last stage fills.
class ChunkReader {
 public:
  ChunkReader(const PointsRequest& req, std::FILE* in, int x_dim, const InputShape& shape)
      : req_(req), in_(in), x_dim_(x_dim), shape_(shape),
        point_bytes_(static_cast<size_t>(x_dim) * static_cast<size_t>(shape.value_bytes)),
        interactive_(isatty(fileno(in)) == 1) {}

  std::shared_ptr<Chunk> next(tbb::flow_control& fc) {
    if (at_end_) {
      fc.stop();
      return nullptr;
    }
    req_.progress.check();
    std::shared_ptr<Chunk> c = take_from_pool();
    c->x.resize(static_cast<size_t>(x_dim_));
    const bool more = req_.input != PointsFormat::Text ? read_binary(*c) : interactive_ ? read_line(*c) : read_text(*c);
    if (!more) {
      fc.stop();
      return nullptr;
    }
    return c;
  }

  void recycle(std::shared_ptr<Chunk> c) {
    std::lock_guard<std::mutex> lock(pool_mutex_);
    pool_.push_back(std::move(c));
  }

  // After the pipeline: a read error or an overlong line ends the run with an error.
  void throw_if_failed() const {
    if (read_failed_) throw PointsError("cannot read points file '" + req_.input_name + "': " + read_error_);
    if (!overlong_.empty()) throw PointsError(overlong_);
  }

 private:
  std::shared_ptr<Chunk> take_from_pool() {
    std::lock_guard<std::mutex> lock(pool_mutex_);
    if (pool_.empty()) return std::make_shared<Chunk>();
    std::shared_ptr<Chunk> c = std::move(pool_.back());
    pool_.pop_back();
    return c;
  }

  void set_overlong() {
    overlong_ = req_.input_name + ":" + std::to_string(lines_read_ + 1) +
                ": the line is longer than 1 MiB; a points file has one point (a few numbers) per line";
  }

  void note_read_end() {
    at_end_ = true;
    if (std::ferror(in_)) read_failed_ = true, read_error_ = reason();
  }

  // A terminal: each line is answered when it is typed.
  bool read_line(Chunk& c) {
    int ch;
    while ((ch = std::getc(in_)) != EOF && ch != '\n' && c.in.size() <= kMaxLineBytes) c.in += static_cast<char>(ch);
    if (c.in.size() > kMaxLineBytes) {
      set_overlong();
      return false;
    }
    ++lines_read_;
    if (ch == '\n') c.in += '\n';
    else note_read_end();
    return !(c.in.empty() && at_end_ && !read_failed_);
  }

  // About kTextChunkBytes of whole lines; the bytes after the last line end wait in pending_.
  bool read_text(Chunk& c) {
    c.in.swap(pending_);
    size_t scanned = 0;
    while (true) {
      const size_t old = c.in.size();
      c.in.resize(old + kTextChunkBytes);
      const size_t got = std::fread(c.in.data() + old, 1, kTextChunkBytes, in_);
      c.in.resize(old + got);
      if (got < kTextChunkBytes) {
        note_read_end();
        break;
      }
      const size_t last_nl = c.in.rfind('\n');
      if (last_nl != std::string::npos && last_nl >= scanned) {
        pending_.assign(c.in, last_nl + 1, std::string::npos);
        c.in.resize(last_nl + 1);
        break;
      }
      if (c.in.size() > kMaxLineBytes) {  // no line end in a megabyte
        set_overlong();
        at_end_ = true;
        c.in.clear();
        break;
      }
      scanned = c.in.size();  // one line longer than a chunk: read on
    }
    lines_read_ += static_cast<long>(std::count(c.in.begin(), c.in.end(), '\n'));
    return !(c.in.empty() && at_end_ && !read_failed_);
  }

  // kBinaryChunkPoints whole points; a stray tail or an npy file longer or shorter than
  // its shape fails the chunk after its whole points.
  bool read_binary(Chunk& c) {
    const bool npy = req_.input == PointsFormat::Npy;
    size_t want = kBinaryChunkPoints;
    if (npy && shape_.count - rows_read_ < want) want = static_cast<size_t>(shape_.count - rows_read_);
    c.in.resize(want * point_bytes_);
    const size_t got = want ? std::fread(c.in.data(), 1, c.in.size(), in_) : 0;
    c.in.resize(got);
    if (got < want * point_bytes_) note_read_end();
    rows_read_ += got / point_bytes_;
    const size_t stray = got % point_bytes_;
    auto fail = [&](std::string message) {
      c.failed = true;
      c.fail_at = got / point_bytes_;
      c.fail_message = std::move(message);
    };
    if (!read_failed_ && stray) {
      fail("ends within a point (" + std::to_string(stray) + " bytes after the last whole one; a point is " +
           std::to_string(x_dim_) + " " + (shape_.value_bytes == 8 ? "f64" : "f32") + " values, " +
           std::to_string(point_bytes_) + " bytes)");
      c.in.resize(got - stray);
    } else if (!read_failed_ && npy && rows_read_ == shape_.count) {
      at_end_ = true;
      if (std::fgetc(in_) != EOF)
        fail("has more data than its shape (" + std::to_string(shape_.count) + ", " + std::to_string(x_dim_) +
             ") holds");
    } else if (!read_failed_ && npy && at_end_ && rows_read_ < shape_.count) {
      fail("ends after " + std::to_string(rows_read_) + " of the " + std::to_string(shape_.count) +
           " points of its shape");
    }
    return !(c.in.empty() && !c.failed && at_end_ && !read_failed_);
  }

  const PointsRequest& req_;
  std::FILE* in_;
  const int x_dim_;
  const InputShape shape_;
  const size_t point_bytes_;
  const bool interactive_;
  std::string pending_;  // text: the bytes after the last whole line read
  bool at_end_ = false;
  uint64_t rows_read_ = 0;
  long lines_read_ = 0;  // whole lines read (text)
  bool read_failed_ = false;
  std::string read_error_;
  std::string overlong_;  // the message for a line over kMaxLineBytes (the read then stops)
  std::mutex pool_mutex_;
  std::vector<std::shared_ptr<Chunk>> pool_;
};

// The pipeline's middle stage: parse, evaluate in batches and format one chunk.
void work_on(Chunk& c, Stream& st, int x_dim, const InputShape& shape, const PointsRequest& req) {
  if (req.input == PointsFormat::Text) {
    parse_text(c, x_dim, req.object_name);
  } else if (!c.failed) {
    parse_binary(c, x_dim, shape.value_bytes);
  } else {
    // Evaluate the whole points before the failure.
    Chunk probe;
    probe.in.swap(c.in);
    probe.x.resize(static_cast<size_t>(x_dim));
    parse_binary(probe, x_dim, shape.value_bytes);
    if (probe.failed) c.fail_at = probe.fail_at, c.fail_message = probe.fail_message;
    c.x.swap(probe.x);
    c.points = probe.points;
  }
  st.evaluate(c);
}

// The pipeline's last stage: the chunks' results in order, their errors reported with
// the line or row they belong to.
class ChunkWriter {
 public:
  ChunkWriter(const PointsRequest& req, std::FILE* out) : req_(req), out_(out) {}

  void write(Chunk& c) {
    if (!c.out.empty() && std::fwrite(c.out.data(), 1, c.out.size(), out_) != c.out.size())
      throw PointsError("cannot write the results: " + reason());
    for (auto& [k, msg] : c.point_errors)
      if (req_.on_point_error) req_.on_point_error(rows_done_ + k, msg);
    stats.points += c.points;
    stats.errors += c.errors;
    if (c.failed) {
      if (req_.input == PointsFormat::Text)
        throw PointsError(req_.input_name + ":" + std::to_string(lines_done_ + static_cast<long>(c.fail_at)) + ": " +
                          c.fail_message);
      throw PointsError("points file '" + req_.input_name + "' row " + std::to_string(rows_done_ + c.fail_at) + ": " +
                        c.fail_message);
    }
    lines_done_ += c.lines;
    rows_done_ += c.points;
    if (req_.written) *req_.written = stats;
    // Kept for a later chunk: its buffers are large, and fresh ones cost page faults.
    c.in.clear();
    c.out.clear();
    c.points = 0;
    c.lines = 0;
    c.errors = 0;
    c.point_errors.clear();
  }

  PointsStats stats;

 private:
  const PointsRequest& req_;
  std::FILE* out_;
  long lines_done_ = 0;
  size_t rows_done_ = 0;
};

}  // namespace

PointsStats eval_points(const PointsRequest& req, std::FILE* in, std::FILE* out) {
  if (!req.tape) throw PointsError("eval_points: no tape");
  Stream st(req);
  const int x_dim = req.tape->x_dim;
  const size_t cols = 1 + static_cast<size_t>(req.tape->s_dim);
  const InputShape shape = read_input_shape(req, in, x_dim);
  st.out_bytes = req.output == PointsFormat::Text ? 0 : req.output == PointsFormat::F32 ? 4 : 8;
  const long header_pos = req.output == PointsFormat::Npy ? start_npy_output(req, out, shape, cols) : -1;

  ChunkReader reader(req, in, x_dim, shape);
  ChunkWriter writer(req, out);
  int threads = req.threads > 0 ? req.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  arena.execute([&] {
    using ChunkPtr = std::shared_ptr<Chunk>;
    tbb::parallel_pipeline(
        static_cast<size_t>(2 * threads + 2),
        tbb::make_filter<void, ChunkPtr>(tbb::filter_mode::serial_in_order,
                                         [&](tbb::flow_control& fc) { return reader.next(fc); }) &
            tbb::make_filter<ChunkPtr, ChunkPtr>(tbb::filter_mode::parallel,
                                                 [&](ChunkPtr c) {
                                                   work_on(*c, st, x_dim, shape, req);
                                                   return c;
                                                 }) &
            tbb::make_filter<ChunkPtr, void>(tbb::filter_mode::serial_in_order, [&](ChunkPtr c) {
              writer.write(*c);
              reader.recycle(std::move(c));
            }));
  });
  reader.throw_if_failed();

  if (header_pos >= 0) {
    std::string h = npy::header_bytes({8, writer.stats.points, cols});
    if (std::fseek(out, header_pos, SEEK_SET) != 0 || std::fwrite(h.data(), 1, h.size(), out) != h.size() ||
        std::fseek(out, 0, SEEK_END) != 0)
      throw PointsError("cannot write the results: " + reason());
  }
  if (std::fflush(out) != 0) throw PointsError("cannot write the results: " + reason());
  return writer.stats;
}

}  // namespace hfx
