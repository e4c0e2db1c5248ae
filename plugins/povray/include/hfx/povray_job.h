// A POV-Ray include as a host asks for it: the whole of `hfx pov` as one library call, for
// the command line, the C API, the Python package and pipeline tools alike. It resolves the
// contained_by box (given, or found over the frames of x[4..], or the model's `-- bounds:`
// comment), chooses the colour conversion (the model's colour space to POV-Ray's linear
// one through OpenColorIO) and the mode (auto: SDL when the model and the conversion have an
// SDL form, else df3), and writes the include and its df3 files atomically (povray.h).
//
//   hfx::pov::IncludeJob job;
//   job.tape = tape;                       // compiled for its a[] (hfx::compile)
//   job.path = "out/ball.inc";
//   job.model_text = program->source().text();   // for its `-- bounds:` line
//   job.declared_colorspace = program->declared_colorspace();
//   hfx::pov::IncludeOutcome r = hfx::pov::make_include(job);   // throws (see below)
//   // r.report.files, r.report.max_gradient, r.region.description, r.why_df3 ...
//
// Errors: hfx::RegionError (no box: the object is unbounded or empty), hfx::color::ColorError
// (the config or a colour space), PovError (the model has no include in the mode asked,
// POV-Ray's limits, writing), hfx::Cancelled (job.progress's flag). Nothing is written then.
#pragma once
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hfx/povray.h"
#include "hfx/progress.h"
#include "hfx/region.h"

namespace hfx::pov {

enum class ModeChoice { Sdl, Df3, Auto };

struct IncludeJob {
  std::shared_ptr<const Tape> tape;
  std::string path;                // the .inc; df3 files go beside it
  std::string prefix;              // "" : from the file name (default_prefix)
  std::string model_name;          // for the header comment (e.g. the model's path)
  std::string model_text;          // the model's source, for its `-- bounds:` line
  std::string declared_colorspace; // the model's `-- colorspace:` (Program::declared_colorspace)
  ModeChoice mode = ModeChoice::Auto;
  std::optional<std::array<double, 6>> box;  // x0, y0, z0, x1, y1, z1; else found
  // Colour: 0-based s[] of r, g, b and opacity (-1: none). default_color: s1..s3 when the
  // object has three attributes or more and `color` is not set.
  int color[3] = {-1, -1, -1};
  int opacity = -1;
  bool default_color = true;
  std::string color_space;  // "" : declared_colorspace, else sRGB
  std::string ocio_config;  // "" : $OCIO, else the bundled hfx.ocio
  // x[4..]: values (0-based index = coordinate - 1; missing: 0) and which of them are fixed
  // (the others are measured and searched over their ranges: the model's `-- bounds:`
  // comment, else 0..1).
  std::vector<double> at;
  std::vector<char> fixed;
  int df3_res = 128;
  int gradient_res = 128;
  double gradient_band_cells = 8;
  SdlLimits limits;
  int threads = 0;
  Progress progress;
};

struct IncludeOutcome {
  IncludeReport report;
  Mode mode = Mode::Sdl;       // the mode written
  std::string why_df3;         // auto chose df3: why (one clause)
  Region region;               // the contained_by box and how it was chosen
  std::size_t frames = 1;      // frames of x[4..] the box was searched over
  std::string prefix;          // the names' prefix used
};

IncludeOutcome make_include(const IncludeJob& job);

// A model's own "-- bounds: x0 x1 y0 y1 z0 z1 [a b ...]" comment: the box, and the ranges of
// x[4..] that follow it. False when there is none (or it is malformed).
bool declared_bounds(const std::string& model_text, double lo[3], double hi[3],
                     std::vector<std::pair<double, double>>* extra = nullptr);

// The names' prefix for an include at `path`: its base name, letters/digits/_ only,
// capitalised (POV-Ray keywords are lower case), "HF..." when it does not start with a letter.
std::string default_prefix(const std::string& path);

// A valid prefix: a letter, then letters, digits or _, at most 32.
bool valid_prefix(const std::string& prefix);

}  // namespace hfx::pov
