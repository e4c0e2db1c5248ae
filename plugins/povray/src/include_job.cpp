// make_include: the box, the colour conversion and the mode of an include, then write_include.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <sstream>

#include "hfx/color.h"
#include "hfx/atomic_file.h"
#include "frames.h"
#include "hfx/povray_job.h"

namespace hfx::pov {

bool declared_bounds(const std::string& text, double lo[3], double hi[3],
                     std::vector<std::pair<double, double>>* extra) {
  size_t p = text.find("-- bounds:");
  if (p == std::string::npos) return false;
  size_t end = text.find('\n', p);
  std::string line = text.substr(p + 10, end == std::string::npos ? std::string::npos : end - p - 10);
  double v[6];
  if (std::sscanf(line.c_str(), "%lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]) != 6) return false;
  for (int a = 0; a < 3; ++a) {
    if (!(v[2 * a + 1] > v[2 * a])) return false;
    lo[a] = v[2 * a], hi[a] = v[2 * a + 1];
  }
  if (extra) {
    std::istringstream rest(line);
    std::vector<double> all;
    double x;
    while (rest >> x) all.push_back(x);
    extra->clear();
    for (size_t i = 6; i + 1 < all.size(); i += 2) extra->push_back({all[i], all[i + 1]});
  }
  return true;
}

std::string default_prefix(const std::string& path) {
  size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  size_t dot = base.find('.');
  if (dot != std::string::npos) base = base.substr(0, dot);
  std::string s;
  for (char c : base) s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) s = "HF" + s;
  // POV-Ray keywords are lower case: a capital first letter never collides with one.
  s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

bool valid_prefix(const std::string& p) {
  bool ok = !p.empty() && std::isalpha(static_cast<unsigned char>(p[0])) && p.size() <= 32;
  for (char c : p) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  return ok;
}

namespace {

// The contained_by box: given, else found by interval culling over the frames, with a
// margin of 2% (at least a little) so that the surface never touches the box; when
// intervals cannot bound the object, the model's '-- bounds:' comment.
void find_box(const IncludeJob& job, IncludeOptions& opt, IncludeOutcome& out) {
  const Tape& tape = *job.tape;
  // The model's comment may give the box and the ranges of x[4..] for the max_gradient
  // measurement and the box search (animations must stay inside the box at every frame).
  std::optional<std::array<double, 6>> declared;
  double l[3], h[3];
  if (declared_bounds(job.model_text, l, h, &opt.extra_range))
    declared = std::array<double, 6>{l[0], l[1], l[2], h[0], h[1], h[2]};
  RegionRequest rr;
  rr.box = job.box;
  rr.frames = rr.box ? std::vector<std::vector<double>>{opt.at}
                     : extra_coordinate_frames(opt.at, opt.fixed, opt.extra_range, tape.x_dim);
  rr.fallback = declared;
  rr.margin_rel = 0.02;
  rr.margin_min = 1e-3;
  rr.threads = job.threads;
  rr.search.cancel = job.progress.cancel;
  rr.object = tape.object_name;
  rr.messages.unbounded = "pov: cannot find a box around object '{object}' (it may be unbounded, or intervals cannot "
                          "bound it); give one with --bbox x0,y0,z0,x1,y1,z1";
  rr.messages.empty = "pov: object '{object}' is empty (F < 0 everywhere in [-1000, 1000]^3)";
  job.progress(0, "bounds");
  out.region = resolve_region(job.tape, rr);
  out.frames = rr.frames.size();
  for (int a = 0; a < 3; ++a) opt.lo[a] = out.region.lo[a], opt.hi[a] = out.region.hi[a];
}

// Colour: the map given, else s1..s3 when there are three attributes or more; the
// conversion from the model's colour space to POV-Ray's scene-linear one (nullopt: no colour).
std::optional<color::Converter> choose_color(const IncludeJob& job, IncludeOptions& opt) {
  const Tape& tape = *job.tape;
  std::copy(job.color, job.color + 3, opt.color);
  opt.opacity = job.opacity;
  if (opt.color[0] < 0 && job.default_color && tape.s_dim >= 3) opt.color[0] = 0, opt.color[1] = 1, opt.color[2] = 2;
  for (int c : {opt.color[0], opt.color[1], opt.color[2], opt.opacity})
    if (c >= tape.s_dim) throw PovError("the attribute s" + std::to_string(c + 1) + " is not one of object '" +
                                        tape.object_name + "' (it has s[" + std::to_string(tape.s_dim) + "])");
  if (opt.color[0] < 0) return std::nullopt;
  std::string space = !job.color_space.empty() ? job.color_space : job.declared_colorspace;
  if (space.empty()) space = color::kModelSpace;
  opt.color_space = space;
  return color::Config::load(job.ocio_config).converter(space, "scene_linear");
}

// auto's df3 reason in one clause: the obstacle without the advice aimed at --mode sdl.
std::string one_clause(std::string w) {
  const std::string cut = "--mode sdl: ";
  if (w.rfind(cut, 0) == 0) w = w.substr(cut.size());
  size_t use = w.find("; use --mode df3");
  if (use != std::string::npos) w = w.substr(0, use);
  return w;
}

}  // namespace

IncludeOutcome make_include(const IncludeJob& job) {
  if (!job.tape) throw PovError("make_include: no compiled object");
  const Tape& tape = *job.tape;
  if (tape.x_dim < 3)
    throw PovError("pov: object '" + tape.object_name + "' has x[" + std::to_string(tape.x_dim) +
                   "]; POV-Ray's isosurfaces need three coordinates (x, y, z): declare the object with x[3]");
  // The output before any work: not a folder, a dangling link or the model itself.
  try {
    check_output(job.path, {job.model_name});
  } catch (const FileError& e) {
    throw PovWriteError(e.what());
  }
  IncludeOutcome out;
  out.prefix = job.prefix.empty() ? default_prefix(job.path) : job.prefix;
  if (!valid_prefix(out.prefix))
    throw PovError("the prefix '" + out.prefix +
                   "' must be a POV-Ray identifier: a letter, then letters, digits or _ (at most 32)");
  IncludeOptions opt;
  opt.path = job.path;
  opt.prefix = out.prefix;
  opt.model_name = job.model_name;
  opt.df3_res = job.df3_res;
  opt.gradient_res = job.gradient_res;
  opt.gradient_band_cells = job.gradient_band_cells;
  opt.limits = job.limits;
  opt.threads = job.threads;
  opt.progress = job.progress.stage(0.05, 1.0);  // after the bounds search
  opt.at = job.at;
  opt.at.resize(tape.x_dim, 0.0);
  opt.fixed = job.fixed;
  job.progress.check();
  find_box(job, opt, out);
  const std::optional<color::Converter> to_linear = choose_color(job, opt);
  if (to_linear) opt.to_linear = &*to_linear;

  // The mode: auto takes SDL when the model and the colour conversion have an SDL form.
  if (job.mode == ModeChoice::Auto) {
    out.why_df3 = sdl_obstacle(tape);
    if (out.why_df3.empty() && to_linear && !fit_color(*to_linear))
      out.why_df3 =
          "the colour conversion from '" + to_linear->from() + "' is not a matrix (nor sRGB decoding and a matrix)";
  }
  opt.mode = job.mode == ModeChoice::Df3 || (job.mode == ModeChoice::Auto && !out.why_df3.empty()) ? Mode::Df3
                                                                                                    : Mode::Sdl;
  job.progress.check();
  try {
    out.report = write_include(job.tape, opt);
  } catch (const PovWriteError&) {
    throw;
  } catch (const PovError& e) {
    // A model beyond POV-Ray's limits: auto falls back to df3.
    if (job.mode != ModeChoice::Auto || opt.mode != Mode::Sdl) throw;
    out.why_df3 = e.what();
    opt.mode = Mode::Df3;
    job.progress.check();
    out.report = write_include(job.tape, opt);
  }
  if (opt.mode == Mode::Df3 && job.mode == ModeChoice::Auto) out.why_df3 = one_clause(out.why_df3);
  out.mode = opt.mode;
  job.progress(1, "writing");
  return out;
}

}  // namespace hfx::pov
