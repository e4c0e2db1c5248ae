// `hfx slice MODEL -o out.png`: a 2-D slice through an object as a PNG.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <cmath>
#include <iostream>

#include "args.h"
#include "common.h"
#include "hfx/color.h"
#include "hfx/sampler.h"
#include "hfx/start_workers.h"
#include "png_writer.h"
#include "hfx/atomic_file.h"

namespace hfx::cli {

namespace {

constexpr int kMaxRes = 16384;

struct Rgb {
  uint8_t r, g, b;
};
constexpr Rgb kInside = {214, 150, 72};
constexpr Rgb kOutside = {236, 238, 242};
constexpr Rgb kSurface = {24, 24, 28};
constexpr Rgb kGrey = {128, 128, 128};
constexpr Rgb kError = {255, 0, 255};

// Pixel class, kept for the surface pass.
enum : uint8_t { kOut = 0, kIn = 1, kErr = 2 };

uint8_t channel(double v) {
  if (!(v > 0)) return 0;  // also NaN
  if (v >= 1) return 255;
  return static_cast<uint8_t>(std::lround(v * 255.0));
}

int parse_int(const std::string& flag, const std::string& text) {
  double v;
  if (!parse_number(text, v) || v != std::floor(v) || std::fabs(v) > 1e9)
    throw usage_error(flag + ": '" + text + "' is not a whole number");
  return static_cast<int>(v);
}

// The image's options, as given (the object's coordinates are checked once it is known).
struct SliceOptions {
  int width = 512, height = 512;
  double x0 = -10, x1 = 10, y0 = -10, y1 = 10;
  int ax = 1, ay = 2;                          // 1-based coordinates across and down the image
  std::vector<std::pair<int, double>> fixed;  // --at
  bool attr = false;
  int threads = 0;
};

SliceOptions parse_slice_options(const Args& args) {
  SliceOptions o;
  bool explicit_height = false;
  if (auto r = args.get("--res")) {
    // N or WxH.
    size_t x = r->find_first_of("xX");
    o.width = parse_int("--res", r->substr(0, x));
    if (x != std::string::npos) {
      o.height = parse_int("--res", r->substr(x + 1));
      explicit_height = true;
    }
    if (o.width < 1 || o.width > kMaxRes || (explicit_height && (o.height < 1 || o.height > kMaxRes)))
      throw usage_error("--res: '" + *r + "' is out of range; give 1.." + std::to_string(kMaxRes) + " pixels");
  }
  if (auto r = args.get("--region")) {
    std::vector<double> v = parse_number_list("--region", *r);
    if (v.size() != 4) throw usage_error("--region: give four numbers x0,x1,y0,y1 (got " + std::to_string(v.size()) + ")");
    o.x0 = v[0], o.x1 = v[1], o.y0 = v[2], o.y1 = v[3];
    if (!(o.x1 > o.x0) || !(o.y1 > o.y0)) throw usage_error("--region: need x0 < x1 and y0 < y1 (got '" + *r + "')");
  }
  // Square pixels unless both sides were given.
  if (!explicit_height)
    o.height = std::clamp(static_cast<int>(std::lround(o.width * (o.y1 - o.y0) / (o.x1 - o.x0))), 1, kMaxRes);
  if (auto r = args.get("--axes")) {
    std::vector<double> v = parse_number_list("--axes", *r);
    if (v.size() != 2 || v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]) || std::fabs(v[0]) > 1e6 ||
        std::fabs(v[1]) > 1e6)
      throw usage_error("--axes: '" + *r + "' must be two coordinate numbers i,j (e.g. 1,3)");
    o.ax = static_cast<int>(v[0]), o.ay = static_cast<int>(v[1]);
    if (o.ax == o.ay) throw usage_error("--axes: the two axes must differ (got '" + *r + "')");
  }
  // --at k=v,... (may be repeated).
  o.fixed = parse_at_lists(args.all("--at"), "3=0.5,4=1");
  o.attr = args.has("--attr");
  // The image is sRGB: attribute colours authored in another space are converted by OCIO.
  if ((args.get("--colorspace") || args.get("--ocio-config")) && !o.attr)
    throw usage_error("--colorspace and --ocio-config apply to --attr images; add --attr");
  if (auto t = args.get("--threads")) {
    o.threads = parse_int("--threads", *t);
    if (o.threads < 1 || o.threads > 1024) throw usage_error("--threads: '" + *t + "' must be 1..1024");
  }
  return o;
}

// The point of the plane at the image's origin: the --at values, 0 elsewhere; the axes and
// the fixed coordinates checked against the object's.
std::vector<double> plane_point(const SliceOptions& o, const ObjectInfo& info) {
  const int dim = info.x_dim;
  auto axis_ok = [&](int k) { return k >= 1 && k <= dim; };
  if (!axis_ok(o.ax) || !axis_ok(o.ay))
    throw usage_error("--axes: object '" + info.name + "' has x[" + std::to_string(dim) + "]; choose two of 1.." +
                      std::to_string(dim) + (dim < 2 ? " (a slice needs at least two coordinates)" : ""));
  std::vector<double> x(static_cast<size_t>(dim), 0.0);
  for (auto [k, v] : o.fixed) {
    if (!axis_ok(k))
      throw usage_error("--at: coordinate " + std::to_string(k) + " does not exist; object '" + info.name +
                        "' has x[" + std::to_string(dim) + "]");
    if (k == o.ax || k == o.ay)
      throw usage_error("--at: coordinate " + std::to_string(k) + " varies across the image (--axes); fix only the others");
    x[k - 1] = v;
  }
  if (o.attr && info.s_dim == 0) throw usage_error("--attr: object '" + info.name + "' declares no s[] attributes to show");
  return x;
}

// --attr: colours are authored in --colorspace, else the model's `-- colorspace:` line, else sRGB.
std::optional<hfx::color::Converter> display_converter(const Args& args, const Model& model) {
  std::string space = args.get("--colorspace").value_or(model.program->declared_colorspace());
  if (space.empty()) space = hfx::color::kModelSpace;
  try {
    hfx::color::Config config = hfx::color::Config::load(args.get("--ocio-config").value_or(""));
    return config.converter(space, "sRGB");
  } catch (const hfx::color::ColorError& e) {
    throw usage_error(e.what());
  }
}

// The picture: inside, outside and error pixels (or s[1..3] as colour with --attr), and the
// surface line where an inside pixel has an outside 4-neighbour.
std::vector<uint8_t> paint_slice(const Slice& slice, const SliceOptions& o, size_t sd,
                                 const std::optional<hfx::color::Converter>& to_display) {
  const int width = o.width, height = o.height;
  const size_t npix = static_cast<size_t>(width) * height;
  std::vector<float> colour;  // s[1..3] of every pixel, in the image's sRGB
  if (o.attr) {
    colour.assign(npix * 3, 0.0f);
    for (size_t p = 0; p < npix; ++p)
      for (size_t k = 0; k < 3 && k < sd; ++k) colour[p * 3 + k] = slice.s[p * sd + k];
    if (to_display && !to_display->is_noop()) to_display->apply(colour.data(), npix);
  }
  std::vector<uint8_t> cls(npix);
  std::vector<uint8_t> rgb(npix * 3);
  for (size_t p = 0; p < npix; ++p) {
    Rgb c;
    if (slice.error[p]) {
      cls[p] = kErr;
      c = kError;
    } else if (slice.f[p] > 0) {
      cls[p] = kIn;
      c = o.attr ? Rgb{channel(colour[p * 3]), channel(colour[p * 3 + 1]), channel(colour[p * 3 + 2])} : kInside;
    } else {
      cls[p] = kOut;
      c = o.attr ? kGrey : kOutside;
    }
    rgb[p * 3] = c.r, rgb[p * 3 + 1] = c.g, rgb[p * 3 + 2] = c.b;
  }
  if (o.attr) return rgb;
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const size_t p = static_cast<size_t>(j) * width + i;
      if (cls[p] != kIn) continue;
      bool edge = (i > 0 && cls[p - 1] == kOut) || (i + 1 < width && cls[p + 1] == kOut) ||
                  (j > 0 && cls[p - width] == kOut) || (j + 1 < height && cls[p + width] == kOut);
      if (edge) rgb[p * 3] = kSurface.r, rgb[p * 3 + 1] = kSurface.g, rgb[p * 3 + 2] = kSurface.b;
    }
  return rgb;
}

void warn_errors(const Slice& slice, size_t npix, const Model& model) {
  const long errors = slice.stats.errors;
  if (errors <= 0) return;
  std::cerr << "hfx: warning: " << errors << " of " << npix << " pixels had runtime errors (shown in magenta)";
  if (!slice.first_error.empty()) {
    std::cerr << "; the first: " << slice.first_error;
    if (slice.first_error_loc.line > 0)
      std::cerr << " at " << model.program->source().name() << ":" << slice.first_error_loc.line << ":"
                << slice.first_error_loc.col;
  }
  std::cerr << "\n";
}

void print_stats(const SliceStats& st, const Tape& tape, double parse_ms) {
  char line[320];
  std::snprintf(line, sizeof line,
                "inside=%ld tiles=%ld culled=%ld leaves=%ld tape=%zu tape_mean=%.1f errors=%ld parse_ms=%.2f "
                "eval_ms=%.2f\n",
                st.inside, st.tiles, st.culled, st.leaves, tape.size(), st.tape_mean, st.errors, parse_ms, st.eval_ms);
  std::cerr << line;
}

int run_slice(const std::vector<std::string>& words) {
  Args args("slice", words,
            std::vector<OptionSpec>{{"-o", true, "--output"}, {"--object"}, {"--a"}, {"--res"}, {"--region"}, {"--axes"}, {"--at"},
             {"--attr", false}, {"--threads"}, {"--stats", false}, {"--colorspace"}, {"--ocio-config"}, {"--timeout"}} +
                compile_limit_options());
  if (args.positionals().size() != 1)
    throw usage_error("slice: give exactly one model; usage: hfx slice MODEL -o out.png");
  auto out_path = args.get("-o");
  if (!out_path || out_path->empty()) throw usage_error("slice: no output file; add -o out.png");
  const SliceOptions o = parse_slice_options(args);

  auto parse_start = std::chrono::steady_clock::now();
  start_workers(o.threads);  // the other threads start while the model is read
  // The output before any work: not a folder, a dangling link or the model itself.
  try {
    check_output(*out_path, {args.positionals()[0]});
  } catch (const FileError& e) {
    throw model_error(e.what());
  }
  Model model = load_model(args.positionals()[0], args);
  int object = select_object(model, args.get("--object"));
  const std::vector<double> x = plane_point(o, model.program->objects()[object]);
  std::optional<hfx::color::Converter> to_display;
  if (o.attr) to_display = display_converter(args, model);
  auto tape = compile_object(model, object, args);
  double parse_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - parse_start).count();

  SliceRequest request;
  request.width = o.width;
  request.height = o.height;
  request.u0 = o.x0, request.u1 = o.x1, request.v0 = o.y0, request.v1 = o.y1;
  request.axis_u = o.ax - 1;
  request.axis_v = o.ay - 1;
  request.at = x;
  request.attributes = o.attr;
  request.threads = o.threads;
  // --timeout: the sampler's cancel flag, set by a watchdog (hfx::TimeLimit).
  TimeLimit limit(Progress{}, timeout_seconds(args));
  request.cancel = limit.progress().cancel;
  Slice slice;
  try {
    slice = sample_slice(tape, request);
  } catch (const Cancelled&) {
    limit.translate();
  }

  const std::vector<uint8_t> rgb = paint_slice(slice, o, static_cast<size_t>(tape->s_dim), to_display);
  warn_errors(slice, static_cast<size_t>(o.width) * o.height, model);
  if (args.has("--stats")) print_stats(slice.stats, *tape, parse_ms);
  std::string error;
  if (!write_png_rgb(*out_path, o.width, o.height, rgb.data(), error)) throw model_error(error);
  return kExitOk;
}

}  // namespace

const Command kSliceCommand = {
    "slice", "render a 2-D slice of an object as a PNG image",
    "usage: hfx slice MODEL -o out.png [--object NAME] [--a LIST] [--res N|WxH]\n"
    "                 [--region x0,x1,y0,y1] [--axes i,j] [--at k=v,...] [--attr]\n\n"
    "Samples F at pixel centres of a plane through the object; image row 0 is the top.\n"
    "Tiles that intervals prove empty or full are skipped, the others evaluated with\n"
    "tapes pruned for them, in single precision, on all cores.\n"
    "Inside (F > 0) and outside are drawn in two tones, the surface as a dark line;\n"
    "pixels with runtime errors in magenta (their count goes to stderr).\n\n"
    "  -o, --output FILE  the PNG to write (atomically: an existing file is replaced only\n"
    "                     by a complete image)\n"
    "  --object NAME      the object (case-insensitive; default: my_model, else the first)\n"
    "  --a LIST           the object's a[] values, exactly a_dim of them (default: zeros)\n"
    "  --res N|WxH        image width N (height from the region's aspect ratio), or both;\n"
    "                     default 512\n"
    "  --region LIST      x0,x1,y0,y1 of the image (default -10,10,-10,10)\n"
    "  --axes i,j         the x coordinates along the horizontal and vertical (default 1,2)\n"
    "  --at k=v,...       values of the other coordinates (default 0)\n"
    "  --attr             show s[1..3] as RGB (clamped to 0..1) inside, grey outside\n"
    "  --colorspace NAME  the colour space s[1..3] are authored in (default sRGB); --attr\n"
    "                     converts them to the image's sRGB with OpenColorIO\n"
    "  --ocio-config FILE the OCIO config (default: $OCIO, else the bundled hfx.ocio)\n"
    "  --threads N        worker threads (default: all cores)\n"
    "  --stats            print one line of key=value figures on stderr: inside= pixel\n"
    "                     count, tiles=, culled=, leaves=, tape= and tape_mean= (mean pruned\n"
    "                     tape at the leaves), errors=, parse_ms= (read, parse and compile),\n"
    "                     eval_ms= (sampling, without parsing or writing the image)\n"
    "  --timeout SECONDS  stop after this long with an error, writing nothing (default: none)\n"
    "  --loop-limit N, --compile-limit N, --tape-limit N, --max-input BYTES\n"
    "                     the limits of evaluation and compiling (docs/robustness.md)\n",
    run_slice};

}  // namespace hfx::cli
