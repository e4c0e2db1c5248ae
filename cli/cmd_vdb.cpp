// `hfx vdb MODEL -o out.vdb`: bake an object into OpenVDB grids (level set, fog, attributes),
// one file, or one per frame of a time-dependent model.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <optional>

#include "args.h"
#include "common.h"
#include "vdb_commands.h"
#include "hfx/bounds.h"
#include "hfx/region.h"
#include "hfx/color.h"
#include "hfx/sampler.h"
#include "hfx/version.h"
#include "hfx/vdb/bake.h"

namespace hfx::cli {

namespace {

constexpr int kMaxPointsPerAxis = 32768;
constexpr int kTimeAxis = 4;  // x[4] is time for --frames

int whole_number(const std::string& flag, const std::string& text, double lo, double hi) {
  double v;
  if (!parse_number(text, v) || v != std::floor(v) || v < lo || v > hi)
    throw usage_error(flag + ": '" + text + "' must be a whole number in " + std::to_string(long(lo)) + ".." +
                      std::to_string(long(hi)));
  return static_cast<int>(v);
}

// "A:B" -> two numbers.
std::pair<double, double> parse_range(const std::string& flag, const std::string& text, const char* example) {
  size_t colon = text.find(':');
  double a, b;
  if (colon == std::string::npos || !parse_number(text.substr(0, colon), a) || !parse_number(text.substr(colon + 1), b))
    throw usage_error(flag + ": '" + text + "' is not a range A:B (e.g. " + example + ")");
  return {a, b};
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    size_t at = text.find(sep, start);
    out.push_back(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) break;
    start = at + 1;
  }
  return out;
}

// --map s1,s2,s3=color: the attributes (0-based) and the grid's name.
vdb::GridMap parse_map(const std::string& text) {
  const std::string example = " (e.g. --map s1,s2,s3=color or --map s4=opacity)";
  size_t eq = text.find('=');
  if (eq == std::string::npos || eq + 1 == text.size())
    throw usage_error("--map: '" + text + "' needs ATTRIBUTES=NAME" + example);
  vdb::GridMap m;
  m.name = text.substr(eq + 1);
  for (char c : m.name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-'))
      throw usage_error("--map: grid name '" + m.name + "' may hold only letters, digits, '_', '.' and '-'");
  for (const std::string& item : split(text.substr(0, eq), ',')) {
    std::string digits = (!item.empty() && (item[0] == 's' || item[0] == 'S')) ? item.substr(1) : item;
    double k;
    if (!parse_number(digits, k) || k != std::floor(k) || k < 1 || k > 1e6)
      throw usage_error("--map: '" + item + "' is not an attribute like s1" + example);
    m.s.push_back(static_cast<int>(k) - 1);
  }
  if (m.s.size() != 1 && m.s.size() != 3)
    throw usage_error("--map: '" + text + "' maps " + std::to_string(m.s.size()) +
                      " attributes; map one (a float grid) or three (a vector grid)" + example);
  return m;
}

// The output file of a frame: a run of '#' in the name becomes the zero-padded frame number,
// else ".####" goes before the extension (out.vdb -> out.0001.vdb).
std::string frame_path(const std::string& path, int frame) {
  size_t hash = path.find('#');
  size_t slash = path.find_last_of('/');
  if (hash != std::string::npos && (slash == std::string::npos || hash > slash)) {
    size_t end = path.find_first_not_of('#', hash);
    if (end == std::string::npos) end = path.size();
    std::string num = std::to_string(frame);
    if (num.size() < end - hash) num.insert(0, end - hash - num.size(), '0');
    return path.substr(0, hash) + num + path.substr(end);
  }
  char num[16];
  std::snprintf(num, sizeof num, ".%04d", frame);
  size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + num;
  return path.substr(0, dot) + num + path.substr(dot);
}

std::string join_numbers(const std::vector<double>& v) {
  std::string s;
  char buf[32];
  for (size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.17g", v[i]);
    if (i) s += ',';
    s += buf;
  }
  return s;
}

// A progress bar on stderr when it is a terminal, shown once a bake has run for a second.
class ProgressBar {
 public:
  ProgressBar() : tty_(isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {}
  ~ProgressBar() { finish(); }
  void set_label(std::string label) { label_ = std::move(label); }
  void update(double fraction) {
    if (!tty_) return;
    auto now = std::chrono::steady_clock::now();
    if (now - start_ < std::chrono::seconds(1)) return;
    std::unique_lock lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock() || now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const int width = 30, filled = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * width);
    std::fprintf(stderr, "\r%s [%s%s] %3d%%", label_.c_str(), std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), static_cast<int>(fraction * 100));
    std::fflush(stderr);
    shown_ = true;
  }
  void finish() {
    std::lock_guard lock(mutex_);
    if (shown_) std::fprintf(stderr, "\r\033[K");
    shown_ = false;
  }

 private:
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_{};
  std::mutex mutex_;
  std::string label_ = "hfx vdb";
  bool shown_ = false;
};

int run_vdb(const std::vector<std::string>& words) {
  Args args("vdb", words,
            {{"-o", true, "--output"}, {"--object"}, {"--a"}, {"--bbox"}, {"--voxel-size"}, {"--res"}, {"--grids"},
             {"--map"}, {"--color-name"}, {"--half", false}, {"--colorspace"}, {"--target-colorspace"},
             {"--ocio-config"}, {"--frames"}, {"--time"}, {"--at"}, {"--band"}, {"--eikonal", false}, {"--units"}, {"--threads"},
             {"--stats", false}});
  if (args.positionals().size() != 1)
    throw usage_error("vdb: give exactly one model; usage: hfx vdb MODEL -o out.vdb (--voxel-size H | --res N)");
  auto out_path = args.get("-o");
  if (!out_path || out_path->empty()) throw usage_error("vdb: no output file; add -o out.vdb");

  // Grid spacing.
  std::optional<double> voxel_size;
  std::optional<int> res;
  if (args.get("--voxel-size") && args.get("--res")) throw usage_error("vdb: give --voxel-size or --res, not both");
  if (auto v = args.get("--voxel-size")) {
    double h;
    if (!parse_number(*v, h) || !(h > 0)) throw usage_error("--voxel-size: '" + *v + "' must be a positive number");
    voxel_size = h;
  } else if (auto r = args.get("--res")) {
    res = whole_number("--res", *r, 1, kMaxPointsPerAxis - 1);
  } else {
    throw usage_error("vdb: give the grid's spacing: --voxel-size H (in model units) or --res N (voxels along the "
                      "box's longest side)");
  }
  float band = 3;
  if (auto b = args.get("--band")) band = static_cast<float>(whole_number("--band", *b, 1, 100));
  std::optional<std::array<double, 6>> bbox;
  if (auto b = args.get("--bbox")) bbox = parse_bbox(*b);
  std::vector<vdb::GridMap> maps;
  for (const std::string& m : args.all("--map")) maps.push_back(parse_map(m));
  const std::string color_name = args.get("--color-name").value_or("color");
  if (color_name.empty() || color_name == "surface" || color_name == "density")
    throw usage_error("--color-name: '" + color_name + "' cannot name the colour grid (e.g. color or Cd)");
  int threads = 0;
  if (auto t = args.get("--threads")) threads = whole_number("--threads", *t, 1, 1024);

  // Frames: x[4] runs from T0 to T1 over frames F0..F1.
  std::optional<std::pair<int, int>> frames;
  std::pair<double, double> times{0, 1};
  if (auto f = args.get("--frames")) {
    auto [a, b] = parse_range("--frames", *f, "1:24");
    if (a != std::floor(a) || b != std::floor(b) || a < 0 || b < a || b > 999999)
      throw usage_error("--frames: '" + *f + "' must be whole frame numbers F0:F1 with 0 <= F0 <= F1");
    frames = {static_cast<int>(a), static_cast<int>(b)};
  }
  if (auto t = args.get("--time")) {
    if (!frames) throw usage_error("--time applies to a frame sequence; add --frames F0:F1");
    times = parse_range("--time", *t, "0:1");
  }
  std::vector<std::pair<int, double>> fixed = parse_at_lists(args.all("--at"), "5=0.5,6=1");

  auto parse_start = std::chrono::steady_clock::now();
  Model model = load_model(args.positionals()[0]);
  int object = select_object(model, args.get("--object"));
  const ObjectInfo& info = model.program->objects()[object];
  if (info.x_dim < 3)
    throw usage_error("vdb: object '" + info.name + "' has x[" + std::to_string(info.x_dim) +
                      "]; a volume needs three coordinates");
  std::vector<double> at(static_cast<size_t>(info.x_dim), 0.0);
  for (auto [k, v] : fixed) {
    if (k < 1 || k > info.x_dim)
      throw usage_error("--at: coordinate " + std::to_string(k) + " does not exist; object '" + info.name + "' has x[" +
                        std::to_string(info.x_dim) + "]");
    if (k <= 3) throw usage_error("--at: x[" + std::to_string(k) + "] spans the grid; fix only x[4] and beyond");
    if (frames && k == kTimeAxis) throw usage_error("--at: x[4] is the time of --frames; give --time T0:T1 instead");
    at[k - 1] = v;
  }
  if (frames && info.x_dim < kTimeAxis)
    throw usage_error("--frames: object '" + info.name + "' has x[" + std::to_string(info.x_dim) +
                      "], no time coordinate x[4]; bake it without --frames");

  // Attribute grids: the colour from s[1..3] by default.
  if (maps.empty() && info.s_dim >= 3) maps.push_back({"color", {0, 1, 2}});
  for (const vdb::GridMap& m : maps)
    for (int s : m.s)
      if (s >= info.s_dim)
        throw usage_error("--map: s" + std::to_string(s + 1) + " does not exist; object '" + info.name + "' has " +
                          (info.s_dim ? "s[1.." + std::to_string(info.s_dim) + "]" : std::string("no attributes")));
  auto is_colour_map = [&](const vdb::GridMap& m) { return m.s.size() == 3 && (m.name == "color" || m.name == color_name); };
  bool want_surface = true, want_density = true;
  if (auto g = args.get("--grids")) {
    want_surface = want_density = false;
    std::vector<vdb::GridMap> chosen;
    for (const std::string& name : split(*g, ',')) {
      if (name == "surface") {
        want_surface = true;
        continue;
      }
      if (name == "density") {
        want_density = true;
        continue;
      }
      auto it = std::find_if(maps.begin(), maps.end(), [&](const vdb::GridMap& m) {
        return m.name == name || (is_colour_map(m) && (name == "color" || name == color_name));
      });
      if (it == maps.end()) {
        std::string known = "surface, density";
        for (const vdb::GridMap& m : maps) known += ", " + (is_colour_map(m) ? color_name : m.name);
        throw usage_error("--grids: no grid '" + name + "'; the grids are " + known +
                          " (add --map s1,s2,s3=color or --map s4=NAME for attribute grids)");
      }
      chosen.push_back(*it);
    }
    maps = chosen;
  }

  // Colours: authored in --colorspace, else the model's `-- colorspace:` line, else sRGB.
  std::string color_from = args.get("--colorspace").value_or(model.program->declared_colorspace());
  if (color_from.empty()) color_from = hfx::color::kModelSpace;
  const std::string color_to = args.get("--target-colorspace").value_or("lin_rec709");
  const bool has_colour = std::any_of(maps.begin(), maps.end(), is_colour_map);
  std::string color_to_name = color_to;
  if (has_colour) {
    try {
      hfx::color::Config config = hfx::color::Config::load(args.get("--ocio-config").value_or(""));
      config.converter(color_from, color_to);
      color_to_name = config.find(color_to);
    } catch (const hfx::color::ColorError& e) {
      throw usage_error(e.what());
    }
  } else if (args.get("--colorspace") || args.get("--target-colorspace")) {
    throw usage_error("--colorspace and --target-colorspace apply to a colour grid; add --map s1,s2,s3=color");
  }
  auto tape = compile_object(model, object, args.get("--a"));
  double parse_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - parse_start).count();

  // Frames to bake: (frame number, time); one entry without --frames.
  std::vector<std::pair<int, double>> jobs;
  if (frames) {
    for (int f = frames->first; f <= frames->second; ++f) {
      double u = frames->second > frames->first ? double(f - frames->first) / (frames->second - frames->first) : 0.0;
      jobs.push_back({f, times.first + u * (times.second - times.first)});
    }
  } else {
    jobs.push_back({0, info.x_dim >= kTimeAxis ? at[kTimeAxis - 1] : 0.0});
  }

  // The box: --bbox, else what interval culling finds (over every frame, so that a sequence
  // shares one grid; a flat object gets some extent); the grid grown by band + 1 voxels on
  // every side so that the narrow band around a surface at the box's faces is whole.
  RegionRequest rr;
  rr.box = bbox;
  for (auto [frame, time] : jobs) {
    rr.frames.push_back(at);
    if (info.x_dim >= kTimeAxis) rr.frames.back()[kTimeAxis - 1] = time;
    rr.frame_labels.push_back(frames ? " at x[4] = " + join_numbers({time}) : std::string());
  }
  rr.on_bounds = [&](size_t f, const Bounds& b) {
    if (b.status == Bounds::Found) std::cerr << "hfx: " << b.describe() << rr.frame_labels[f] << "\n";
  };
  rr.flat_margin = 0.5;
  rr.voxel_size = voxel_size;
  rr.res = res;
  rr.grid_pad_cells = static_cast<int>(band) + 1;
  rr.max_points_per_axis = kMaxPointsPerAxis;
  rr.threads = threads;
  rr.object = info.name;
  rr.messages.unbounded = "object '{object}' may reach the faces of the search box [-1000, 1000]^3{frame} (or "
                          "intervals cannot bound it there); give the box to bake with --bbox x0,y0,z0,x1,y1,z1";
  rr.messages.empty = "object '{object}' is empty: F < 0 everywhere in [-1000, 1000]^3" +
                      std::string(frames ? " at every frame" : "") + "; nothing to bake (check --a and --at)";
  rr.messages.too_many_points = "vdb: the voxel size {h} gives {points} points along {axis}; at most " +
                                std::to_string(kMaxPointsPerAxis) + ": use a larger --voxel-size or a smaller --res";
  const Region region = resolve_region_or_fail(tape, rr);
  const double h = region.h;
  BoxRequest box = region.box();
  box.threads = threads;

  std::vector<double> a_values(static_cast<size_t>(info.a_dim), 0.0);
  if (auto a = args.get("--a")) a_values = parse_number_list("--a", *a);
  char geometry[256];
  std::snprintf(geometry, sizeof geometry, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", region.lo[0], region.lo[1],
                region.lo[2], region.hi[0], region.hi[1], region.hi[2]);

  ProgressBar bar;
  for (auto [frame, time] : jobs) {
    vdb::BakeRequest req;
    req.box = box;
    req.box.at = at;
    if (info.x_dim >= kTimeAxis) req.box.at[kTimeAxis - 1] = time;
    req.surface = want_surface;
    req.density = want_density;
    req.maps = maps;
    req.color_name = color_name;
    req.color_from = color_from;
    req.color_to = color_to;
    req.ocio_config = args.get("--ocio-config").value_or("");
    req.half = args.has("--half");
    req.half_width = band;
    req.eikonal = args.has("--eikonal");
    req.allow_empty = frames.has_value();
    req.metadata = {{"hfx_model", model.path},
                    {"hfx_object", info.name},
                    {"hfx_a", join_numbers(a_values)},
                    {"hfx_units", args.get("--units").value_or("model units")},
                    {"hfx_bbox", geometry},
                    {"hfx_voxel_size", join_numbers({h})}};
    if (info.x_dim > 3) {
      // Every coordinate beyond x[3]: x[4], x[5], ...
      req.metadata.push_back({"hfx_x", join_numbers(std::vector<double>(req.box.at.begin() + 3, req.box.at.end()))});
      req.metadata.push_back({"hfx_time", join_numbers({req.box.at[kTimeAxis - 1]})});
    }
    if (frames) req.metadata.push_back({"hfx_frame", std::to_string(frame)});
    if (has_colour) {
      req.metadata.push_back({"hfx_colorspace", color_to_name});
      req.metadata.push_back({"hfx_colorspace_authored", color_from});
    }
    const std::string path = frames ? frame_path(*out_path, frame) : *out_path;
    bar.set_label("hfx vdb " + path);
    req.progress = [&bar](double f) { bar.update(f); };
    vdb::BakeStats st;
    try {
      st = vdb::bake_vdb(tape, req, path);
    } catch (const vdb::BakeError& e) {
      bar.finish();
      throw model_error(e.what());
    }
    bar.finish();
    if (st.sample.errors > 0) {
      std::cerr << "hfx: warning: " << st.sample.errors << " grid points had runtime errors (baked as outside)";
      if (!st.first_error.empty()) std::cerr << "; the first: " << runtime_error_text(*tape, st.first_error, st.first_error_loc);
      std::cerr << "\n";
    }
    if (st.attribute_errors > 0)
      std::cerr << "hfx: warning: " << st.attribute_errors << " of " << st.attribute_points
                << " attribute evaluations had runtime errors (written as 0)\n";
    if (frames && st.surface_voxels == 0)
      std::cerr << "hfx: warning: frame " << frame << " (x[4] = " << time << ") has no surface in the box\n";
    std::string grids;
    for (const vdb::GridSummary& g : st.grids) grids += (grids.empty() ? "" : ", ") + g.name + " (" + g.type + ")";
    std::cerr << "hfx: wrote " << path << ": " << grids << "; " << box.nx << "x" << box.ny << "x" << box.nz
              << " points of " << h << "\n";
    if (args.has("--stats")) {
      long active = 0;
      for (const vdb::GridSummary& g : st.grids) active = std::max(active, g.active_voxels);
      char line[512];
      std::snprintf(line, sizeof line,
                    "frame=%d surface_voxels=%ld blocks=%ld culled=%ld leaves=%ld tape=%zu tape_mean=%.1f errors=%ld "
                    "attr_points=%ld attr_errors=%ld parse_ms=%.2f sample_ms=%.2f rebuild_ms=%.2f attr_ms=%.2f "
                    "write_ms=%.2f total_ms=%.2f voxels_per_s=%.3g\n",
                    frame, st.surface_voxels, st.sample.blocks, st.sample.culled, st.sample.leaves, tape->size(),
                    st.sample.tape_mean, st.sample.errors, st.attribute_points, st.attribute_errors, parse_ms,
                    st.sample_ms, st.rebuild_ms, st.attribute_ms, st.write_ms, st.total_ms,
                    st.total_ms > 0 ? st.surface_voxels / (st.total_ms / 1000) : 0.0);
      std::cerr << line;
    }
  }
  return kExitOk;
}

}  // namespace

const Command kVdbCommand = {
    "vdb", kVdbSummary,
    "usage: hfx vdb MODEL -o out.vdb (--voxel-size H | --res N) [--bbox x0,y0,z0,x1,y1,z1]\n"
    "               [--object NAME] [--a LIST] [--grids LIST] [--map s1,s2,s3=color --map s4=NAME ...]\n"
    "               [--color-name NAME] [--half] [--colorspace IN] [--target-colorspace OUT]\n"
    "               [--frames F0:F1 [--time T0:T1]] [--at k=v,...] [--band N] [--threads N] [--stats]\n\n"
    "Samples the object on a regular grid (interval culling, pruned tapes, all cores; only\n"
    "the blocks near the surface are evaluated) and writes an OpenVDB file atomically:\n"
    "  surface   narrow-band level set (negative inside, redistanced)\n"
    "  density   fog volume: 0 outside, 1 inside, a ramp across the band's inner half\n"
    "  color     Vec3f colour from s[1..3] in the target scene-linear space\n"
    "  NAME      one grid per other --map, on the band, extended off the surface\n"
    "Grid points with runtime errors are baked as outside; attributes there are 0.\n\n"
    "  -o, --output FILE        the .vdb to write (a frame sequence: out.vdb -> out.0001.vdb,\n"
    "                           or a run of # in the name: out.####.vdb)\n"
    "  --voxel-size H           grid spacing in model units, or\n"
    "  --res N                  N voxels along the box's longest side\n"
    "  --bbox x0,y0,z0,x1,y1,z1 the box to bake (grown by band+1 voxels on every side);\n"
    "                           default: the object's bounds found by interval culling\n"
    "  --object NAME            the object (default: my_model, else the first)\n"
    "  --a LIST                 the object's a[] values\n"
    "  --grids LIST             the grids to write, e.g. surface,color (default: surface,\n"
    "                           density and every mapped grid)\n"
    "  --map LIST=NAME          attributes to a grid: three make a Vec3f grid, one a float\n"
    "                           grid; 'color' is the colour (default: s1,s2,s3=color when the\n"
    "                           object has s[3] or more)\n"
    "  --color-name NAME        the colour grid's name: color (Blender, default) or Cd (Houdini)\n"
    "  --colorspace IN          the space s[1..3] are authored in (default: the model's\n"
    "                           `-- colorspace:` line, else sRGB)\n"
    "  --target-colorspace OUT  the space written (default lin_rec709; e.g. ACEScg)\n"
    "  --ocio-config FILE       the OCIO config (default: $OCIO, else the bundled hfx.ocio)\n"
    "  --half                   store float grids as 16-bit halves\n"
    "  --frames F0:F1           one file per frame, with x[4] (time) from --time T0:T1\n"
    "                           (default 0:1) spread evenly over the frames\n"
    "  --at k=v,...             fix the coordinates beyond x[3] (default 0), e.g. 5=0.5,6=1\n"
    "  --band N                 the level set's half width in voxels (default 3)\n"
    "  --eikonal                exact distances by fast sweeping (CSG edges; 5-10x slower than\n"
    "                           the default first-order |F|/|grad F|)\n"
    "  --units NAME             what one model unit is, for the metadata (e.g. m, cm)\n"
    "  --threads N              worker threads (default: all cores)\n"
    "  --stats                  one line of key=value figures per file on stderr\n",
    run_vdb};

}  // namespace hfx::cli
