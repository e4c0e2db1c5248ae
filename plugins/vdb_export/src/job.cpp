// A whole bake request (hfx/vdb/job.h): the model and object, the checks of the request, the
// frame schedule, the box over every frame, the metadata and one bake_vdb per frame. No
// OpenVDB here (bake.cpp has it).
#include "hfx/vdb/job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <optional>

#include "hfx/atomic_file.h"
#include "hfx/color.h"
#include "hfx/color_model.h"
#include "hfx/memory_limit.h"
#include "hfx/compile.h"
#include "hfx/version.h"

namespace hfx::vdb {
namespace {

constexpr int kTimeAxis = 4;  // x[4] is time for frames
// Shares of the job's progress: the bounds search (when the box is found), then the frames.
constexpr double kBoundsShare = 0.05;

BakeError bad(const std::string& message) { return BakeError(message, BakeError::BadRequest); }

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

std::string first_error_text(const SourceFile& file, const std::vector<Diagnostic>& diags) {
  for (const Diagnostic& d : diags)
    if (d.severity == Severity::Error) return format_diagnostic(file, d);
  return {};
}

// The program of the job: given, or parsed from model_path.
std::shared_ptr<const Program> load(const BakeJob& job) {
  if (job.program) return job.program;
  if (job.model_path.empty()) throw bad("no model: give a model file, a parsed program or a compiled object");
  std::ifstream in(job.model_path, std::ios::binary);
  if (!in.is_open()) throw BakeError("cannot open '" + job.model_path + "' (check the path)");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw BakeError("cannot read '" + job.model_path + "'");
  std::vector<Diagnostic> diags;
  std::shared_ptr<const Program> program = Program::parse(job.model_path, text, diags);
  if (job.on_diagnostic)
    for (const Diagnostic& d : diags) job.on_diagnostic(d);
  if (!program || has_errors(diags)) {
    std::string why = job.on_diagnostic ? " (see above)" : ":\n" + first_error_text(SourceFile(job.model_path, text), diags);
    throw BakeError("'" + job.model_path + "' has errors" + why);
  }
  if (program->objects().empty()) throw BakeError("'" + job.model_path + "' defines no object");
  return program;
}

// The bisection of tile_box in units of the alignment: the box [lo, hi) of units cut into
// `count` tiles; `index` 1-based. Returns false when some tile would be empty.
bool split_units(int lo[3], int hi[3], int count, int index) {
  if (count == 1) return true;
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
  const int len = hi[axis] - lo[axis];
  if (len < 2) return false;
  const int first = count / 2, second = count - first;
  int cut = lo[axis] + int(std::lround(double(len) * first / count));
  cut = std::clamp(cut, lo[axis] + 1, hi[axis] - 1);
  // Every tile must get at least one unit: check both halves when looking for feasibility.
  int l2[3] = {lo[0], lo[1], lo[2]}, h2[3] = {hi[0], hi[1], hi[2]};
  h2[axis] = cut;
  int l3[3] = {lo[0], lo[1], lo[2]}, h3[3] = {hi[0], hi[1], hi[2]};
  l3[axis] = cut;
  if (index == 0) return split_units(l2, h2, first, 0) && split_units(l3, h3, second, 0);
  if (index <= first) {
    std::copy(l2, l2 + 3, lo), std::copy(h2, h2 + 3, hi);
    return split_units(lo, hi, first, index);
  }
  std::copy(l3, l3 + 3, lo), std::copy(h3, h3 + 3, hi);
  return split_units(lo, hi, second, index - first);
}

void hash_bytes(uint64_t& h, const std::string& text) {
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  h ^= 0xff;  // a separator, so that ("ab", "c") and ("a", "bc") differ
  h *= 1099511628211ull;
}

}  // namespace

TileSpec tile_box(const int n[3], int index, int count) {
  if (count < 1 || count > kMaxTiles)
    throw bad("--tile: " + std::to_string(count) + " tiles; give 1.." + std::to_string(kMaxTiles));
  if (index < 1 || index > count)
    throw bad("--tile: tile " + std::to_string(index) + " of " + std::to_string(count) + " does not exist; give i/N with 1 <= i <= N");
  for (int u = 128; u >= 8; u /= 2) {
    int lo[3] = {0, 0, 0}, hi[3];
    for (int a = 0; a < 3; ++a) hi[a] = (std::max(n[a], 1) + u - 1) / u;
    int flo[3] = {0, 0, 0}, fhi[3] = {hi[0], hi[1], hi[2]};
    if (!split_units(flo, fhi, count, 0)) continue;
    split_units(lo, hi, count, index);
    TileSpec t;
    t.index = index;
    t.count = count;
    t.alignment = u;
    for (int a = 0; a < 3; ++a) {
      t.lo[a] = lo[a] * u;
      t.hi[a] = std::min(hi[a] * u, std::max(n[a], 1)) - 1;
    }
    return t;
  }
  throw bad("--tile: the grid of " + std::to_string(n[0]) + "x" + std::to_string(n[1]) + "x" + std::to_string(n[2]) +
            " points is too small for " + std::to_string(count) +
            " tiles of whole 8^3 leaves; use fewer tiles or a finer grid");
}

std::string tile_path(const std::string& path, int index, int count) {
  std::string num = std::to_string(index), total = std::to_string(count);
  if (num.size() < total.size()) num.insert(0, total.size() - num.size(), '0');
  const std::string suffix = ".tile" + num + "of" + total;
  size_t slash = path.find_last_of('/');
  size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + suffix;
  return path.substr(0, dot) + suffix + path.substr(dot);
}

std::string bake_id(const std::string& model_text, const BakeRequest& r) {
  uint64_t h = 14695981039346656037ull;
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    hash_bytes(h, buf);
  };
  hash_bytes(h, "hfx-bake-1");
  hash_bytes(h, HFX_VERSION_STRING);
  hash_bytes(h, model_text);
  const BoxRequest& b = r.box;
  for (double v : {double(b.nx), double(b.ny), double(b.nz), b.x0, b.y0, b.z0, b.h}) num(v);
  for (int a = 0; a < 3; ++a) num(b.axis[a]);
  hash_bytes(h, "at");
  for (double v : b.at) num(v);
  hash_bytes(h, "s_in");
  for (double v : b.s_in) num(v);
  hash_bytes(h, std::string(r.surface ? "S" : "-") + (r.density ? "D" : "-") + (r.half ? "H" : "-") +
                    (r.eikonal ? "E" : "-"));
  for (const GridMap& m : r.maps) {
    hash_bytes(h, m.name);
    for (int s : m.s) num(s);
  }
  hash_bytes(h, r.color_name);
  hash_bytes(h, r.color_from);
  hash_bytes(h, r.color_to);
  hash_bytes(h, r.ocio_config);
  num(r.half_width);
  for (const auto& [key, value] : r.metadata) {
    if (key == "hfx_bake_id") continue;
    hash_bytes(h, key);
    hash_bytes(h, value);
  }
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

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

namespace {

// The request's own checks, before the model is read.
void check_request(const BakeJob& job) {
  if (job.output.empty()) throw bad("vdb: no output file; add -o out.vdb");
  if (job.voxel_size && job.res) throw bad("vdb: give --voxel-size or --res, not both");
  if (job.voxel_size && !(*job.voxel_size > 0 && std::isfinite(*job.voxel_size)))
    throw bad("--voxel-size: '" + std::to_string(*job.voxel_size) + "' must be a positive number");
  if (job.res && (*job.res < 1 || *job.res > kMaxPointsPerAxis - 1))
    throw bad("--res: '" + std::to_string(*job.res) + "' must be a whole number in 1.." +
              std::to_string(kMaxPointsPerAxis - 1));
  if (!job.voxel_size && !job.res)
    throw bad("vdb: give the grid's spacing: --voxel-size H (in model units) or --res N (voxels along the box's "
              "longest side)");
  if (job.band < 1 || job.band > 100) throw bad("--band: '" + std::to_string(job.band) + "' must be a whole number in 1..100");
  if (job.color_name.empty() || job.color_name == "surface" || job.color_name == "density")
    throw bad("--color-name: '" + job.color_name + "' cannot name the colour grid (e.g. color or Cd)");
  if (job.tile && job.eikonal)
    throw bad("--tile: an --eikonal bake cannot be tiled (fast sweeping is not local to a tile); bake it in one "
              "piece or without --eikonal");
  if (job.tile && (job.tile->count < 1 || job.tile->count > kMaxTiles || job.tile->index < 1 ||
                   job.tile->index > job.tile->count))
    throw bad("--tile: '" + std::to_string(job.tile->index) + "/" + std::to_string(job.tile->count) +
              "' must be i/N with 1 <= i <= N <= " + std::to_string(kMaxTiles));
  if (job.frames && (job.frames->first < 0 || job.frames->last < job.frames->first))
    throw bad("--frames: '" + std::to_string(job.frames->first) + ":" + std::to_string(job.frames->last) +
              "' must be whole frame numbers F0:F1 with 0 <= F0 <= F1");
}

// The object baked: from the compiled tape given, else found in the model by name.
struct BakedObject {
  std::shared_ptr<const Program> program;  // null for a tape without its program
  int index = -1;
  std::string name;
  int x_dim = 0, s_dim = 0, a_dim = -1;
};

BakedObject find_baked_object(const BakeJob& job) {
  BakedObject o;
  if (job.tape) {
    o.name = job.tape->object_name;
    o.x_dim = job.tape->x_dim;
    o.s_dim = job.tape->s_dim;
    if (job.program) o.program = job.program;
  } else {
    o.program = load(job);
    if (job.object.empty()) {
      o.index = o.program->default_object();
    } else {
      o.index = o.program->find_object(job.object);
      if (o.index < 0) {
        std::string list;
        for (const ObjectInfo& info : o.program->objects()) list += (list.empty() ? "" : ", ") + info.name;
        throw bad("no object '" + job.object + "' in '" + job.model_path + "'; available: " + list);
      }
    }
    const ObjectInfo& info = o.program->objects()[o.index];
    o.name = info.name;
    o.x_dim = info.x_dim;
    o.s_dim = info.s_dim;
    o.a_dim = info.a_dim;
  }
  if (o.x_dim < 3)
    throw bad("vdb: object '" + o.name + "' has x[" + std::to_string(o.x_dim) + "]; a volume needs three coordinates");
  return o;
}

// x[1..]: the --at values for x[4..], 0 elsewhere.
std::vector<double> fixed_coordinates(const BakeJob& job, const BakedObject& o) {
  std::vector<double> at(static_cast<size_t>(o.x_dim), 0.0);
  for (auto [k, v] : job.at) {
    if (k < 1 || k > o.x_dim)
      throw bad("--at: coordinate " + std::to_string(k) + " does not exist; object '" + o.name + "' has x[" +
                std::to_string(o.x_dim) + "]");
    if (k <= 3) throw bad("--at: x[" + std::to_string(k) + "] spans the grid; fix only x[4] and beyond");
    if (job.frames && k == kTimeAxis) throw bad("--at: x[4] is the time of --frames; give --time T0:T1 instead");
    at[k - 1] = v;
  }
  if (job.frames && o.x_dim < kTimeAxis)
    throw bad("--frames: object '" + o.name + "' has x[" + std::to_string(o.x_dim) +
              "], no time coordinate x[4]; bake it without --frames");
  return at;
}

// The grids written: the level set, the fog, the attribute grids (the colour from s[1..3] by
// default), as --grids chooses; and the colour spaces of a colour grid.
struct GridChoice {
  std::vector<GridMap> maps;
  bool surface = true, density = true;
  bool has_colour = false;
  std::string color_from, color_to, color_to_name;
};

GridChoice choose_grids(const BakeJob& job, const BakedObject& o) {
  GridChoice c;
  c.maps = job.maps;
  if (c.maps.empty() && job.default_color && o.s_dim >= 3) c.maps.push_back({"color", {0, 1, 2}});
  for (const GridMap& m : c.maps)
    for (int s : m.s)
      if (s < 0 || s >= o.s_dim)
        throw bad("--map: s" + std::to_string(s + 1) + " does not exist; object '" + o.name + "' has " +
                  (o.s_dim ? "s[1.." + std::to_string(o.s_dim) + "]" : std::string("no attributes")));
  const std::string& color_name = job.color_name;
  auto is_colour_map = [&](const GridMap& m) { return m.s.size() == 3 && (m.name == "color" || m.name == color_name); };
  if (job.grids) {
    c.surface = c.density = false;
    std::vector<GridMap> chosen;
    for (const std::string& g : *job.grids) {
      if (g == "surface") {
        c.surface = true;
        continue;
      }
      if (g == "density") {
        c.density = true;
        continue;
      }
      auto it = std::find_if(c.maps.begin(), c.maps.end(), [&](const GridMap& m) {
        return m.name == g || (is_colour_map(m) && (g == "color" || g == color_name));
      });
      if (it == c.maps.end()) {
        std::string known = "surface, density";
        for (const GridMap& m : c.maps) known += ", " + (is_colour_map(m) ? color_name : m.name);
        throw bad("--grids: no grid '" + g + "'; the grids are " + known +
                  " (add --map s1,s2,s3=color or --map s4=NAME for attribute grids)");
      }
      chosen.push_back(*it);
    }
    c.maps = chosen;
  }
  // Colours: authored in `colorspace`, else the model's `-- colorspace:` line, else sRGB.
  c.color_from = job.colorspace;
  if (c.color_from.empty() && o.program) c.color_from = o.program->declared_colorspace();
  if (c.color_from.empty()) c.color_from = hfx::color::kModelSpace;
  c.color_to = job.target_colorspace.empty() ? "lin_rec709" : job.target_colorspace;
  c.has_colour = std::any_of(c.maps.begin(), c.maps.end(), is_colour_map);
  c.color_to_name = c.color_to;
  if (c.has_colour) {
    try {
      hfx::color::Config config = hfx::color::Config::load(job.ocio_config);
      config.converter(c.color_from, c.color_to);
      c.color_to_name = config.find(c.color_to);
    } catch (const hfx::color::ColorError& e) {
      throw bad(e.what());
    }
  } else if (!job.colorspace.empty() || !job.target_colorspace.empty()) {
    throw bad("--colorspace and --target-colorspace apply to a colour grid; add --map s1,s2,s3=color");
  }
  return c;
}

// The tape: the job's, else the object compiled with its a[] (checked against a_dim) in the
// space the colours are authored in (docs/color.md). a_values: the a[] used.
std::shared_ptr<const Tape> compile_baked_object(const BakeJob& job, const BakedObject& o,
                                                 std::vector<double>& a_values) {
  if (job.tape) {
    if (job.a) a_values = *job.a;
    return job.tape;
  }
  CompileOptions options = job.compile_options;
  options.a.clear();
  if (job.a) {
    options.a = *job.a;
    if (static_cast<int>(options.a.size()) != o.a_dim)
      throw bad("--a: object '" + o.name + "' takes " + std::to_string(o.a_dim) + " value" + (o.a_dim == 1 ? "" : "s") +
                " (a[" + std::to_string(o.a_dim) + "]) but " + std::to_string(options.a.size()) + " were given");
  }
  options.a.resize(static_cast<size_t>(o.a_dim), 0.0);
  a_values = options.a;
  std::vector<Diagnostic> diags;
  auto tape = hfx::color::compile_in_color_space(*o.program, o.index, options, {job.ocio_config, job.colorspace}, diags);
  if (job.on_diagnostic)
    for (const Diagnostic& d : diags) job.on_diagnostic(d);
  if (!tape || has_errors(diags))
    throw BakeError("object '" + o.name + "' could not be compiled" +
                    (job.on_diagnostic ? std::string(" (see above)")
                                       : ":\n" + first_error_text(o.program->source(), diags)));
  return tape;
}

// Frames to bake: (frame number, time); one entry without frames.
std::vector<std::pair<int, double>> frame_list(const BakeJob& job, const std::vector<double>& at) {
  std::vector<std::pair<int, double>> frames;
  if (job.frames) {
    const FrameRange& fr = *job.frames;
    for (int f = fr.first; f <= fr.last; ++f) {
      double u = fr.last > fr.first ? double(f - fr.first) / (fr.last - fr.first) : 0.0;
      frames.push_back({f, fr.t0 + u * (fr.t1 - fr.t0)});
    }
  } else {
    frames.push_back({0, static_cast<int>(at.size()) >= kTimeAxis ? at[kTimeAxis - 1] : 0.0});
  }
  return frames;
}

// The box: given, else what interval culling finds (over every frame, so that a sequence
// shares one grid; a flat object gets some extent); the grid grown by band + 1 voxels on
// every side so that the narrow band around a surface at the box's faces is whole.
Region bake_region(const BakeJob& job, const std::shared_ptr<const Tape>& tape, const std::string& name,
                   const std::vector<double>& at, const std::vector<std::pair<int, double>>& frames) {
  const Progress& progress = job.progress;
  if (!job.box) progress(0, "bounds");
  RegionRequest rr;
  rr.box = job.box;
  for (auto [frame, time] : frames) {
    rr.frames.push_back(at);
    if (static_cast<int>(at.size()) >= kTimeAxis) rr.frames.back()[kTimeAxis - 1] = time;
    rr.frame_labels.push_back(job.frames ? " at x[4] = " + join_numbers({time}) : std::string());
  }
  rr.search.cancel = progress.cancel;
  rr.on_bounds = [&](size_t f, const Bounds& b) {
    if (b.status == Bounds::Found && job.on_bounds) job.on_bounds(b.describe() + rr.frame_labels[f]);
    progress(kBoundsShare * double(f + 1) / double(frames.size()), "bounds");
    progress.check();
  };
  rr.flat_margin = 0.5;
  rr.voxel_size = job.voxel_size;
  rr.res = job.res;
  rr.grid_pad_cells = job.band + 1;
  rr.max_points_per_axis = kMaxPointsPerAxis;
  rr.threads = job.threads;
  rr.object = name;
  rr.messages.unbounded = "object '{object}' may reach the faces of the search box [-1000, 1000]^3{frame} (or "
                          "intervals cannot bound it there); give the box to bake with --bbox x0,y0,z0,x1,y1,z1";
  rr.messages.empty = "object '{object}' is empty: F < 0 everywhere in [-1000, 1000]^3" +
                      std::string(job.frames ? " at every frame" : "") + "; nothing to bake (check --a and --at)";
  rr.messages.too_many_points = "vdb: the voxel size {h} gives {points} points along {axis}; at most " +
                                std::to_string(kMaxPointsPerAxis) + ": use a larger --voxel-size or a smaller --res";
  try {
    return resolve_region(tape, rr);
  } catch (const RegionError& e) {
    throw BakeError(e.what(), e.kind == RegionError::Unbounded || e.kind == RegionError::Empty ? BakeError::Failed
                                                                                             : BakeError::BadRequest);
  }
}

// The memory, before any sampling: per band voxel, each grid's value (halves: 2 bytes) and
// as much again for the trees' partly filled leaves and the sampler's blocks.
void check_bake_memory(const BakeJob& job, const BoxRequest& box, const GridChoice& grids,
                       const std::optional<TileSpec>& tile) {
  const double value = job.half ? 2 : 4;
  double per_voxel = 4.0 + (grids.density ? value : 0);  // the level set is always built
  for (const GridMap& m : grids.maps) per_voxel += value * double(m.s.size());
  long n[3] = {box.nx, box.ny, box.nz};
  if (tile)
    for (int a = 0; a < 3; ++a) n[a] = tile->hi[a] - tile->lo[a] + 1;
  try {
    check_memory(band_memory_estimate(n[0], n[1], n[2], 2.0 * job.band + 1, 2 * per_voxel), job.max_memory,
                 std::string(tile ? "the tile" : "the bake") + " of " + std::to_string(n[0]) + "x" +
                     std::to_string(n[1]) + "x" + std::to_string(n[2]) + " points",
                 kMaxMemoryHint, "a coarser grid or tiles (--tile i/N)");
  } catch (const MemoryLimitError& e) {
    throw bad(e.what());
  }
}

// What every frame's request shares.
struct FrameBase {
  BoxRequest box;
  std::vector<double> at;
  const GridChoice* grids;
  std::optional<TileSpec> tile;
  std::vector<std::pair<std::string, std::string>> metadata;  // the model, object, a[], box
};

// One frame's request, its metadata ending with its bake id.
BakeRequest frame_request(const BakeJob& job, const FrameBase& base, int frame, double time,
                          const std::string& model_text) {
  BakeRequest req;
  req.box = base.box;
  req.box.at = base.at;
  const int x_dim = static_cast<int>(base.at.size());
  if (x_dim >= kTimeAxis) req.box.at[kTimeAxis - 1] = time;
  const GridChoice& g = *base.grids;
  req.surface = g.surface;
  req.density = g.density;
  req.maps = g.maps;
  req.color_name = job.color_name;
  req.color_from = g.color_from;
  req.color_to = g.color_to;
  req.ocio_config = job.ocio_config;
  req.half = job.half;
  req.half_width = static_cast<float>(job.band);
  req.eikonal = job.eikonal;
  req.allow_empty = job.frames.has_value() || base.tile.has_value();  // a tile may hold no surface
  req.tile = base.tile;
  req.metadata = base.metadata;
  if (x_dim > 3) {
    // Every coordinate beyond x[3]: x[4], x[5], ...
    req.metadata.push_back({"hfx_x", join_numbers(std::vector<double>(req.box.at.begin() + 3, req.box.at.end()))});
    req.metadata.push_back({"hfx_time", join_numbers({req.box.at[kTimeAxis - 1]})});
  }
  if (job.frames) req.metadata.push_back({"hfx_frame", std::to_string(frame)});
  if (g.has_colour) {
    req.metadata.push_back({"hfx_colorspace", g.color_to_name});
    req.metadata.push_back({"hfx_colorspace_authored", g.color_from});
  }
  req.metadata.push_back({"hfx_bake_id", bake_id(model_text, req)});
  req.space_check = job.space_check;
  return req;
}

}  // namespace

BakeJobResult bake(const BakeJob& job) {
  using Clock = std::chrono::steady_clock;
  const Progress& progress = job.progress;
  progress.check();
  check_request(job);

  auto parse_start = Clock::now();
  BakeJobResult result;
  const BakedObject object = find_baked_object(job);
  const std::vector<double> at = fixed_coordinates(job, object);
  const GridChoice grids = choose_grids(job, object);
  std::vector<double> a_values;
  const std::shared_ptr<const Tape> tape = compile_baked_object(job, object, a_values);
  if (!job.tape) result.parse_ms = std::chrono::duration<double, std::milli>(Clock::now() - parse_start).count();
  result.tape = tape;
  progress.check();
  const std::vector<std::pair<int, double>> frames = frame_list(job, at);

  // Every output before any work: a folder, a dangling link, the model itself are errors now,
  // not after the bake. With tiles the count is known, so are the names.
  auto path_of = [&](int frame) {
    std::string p = job.frames ? frame_path(job.output, frame) : job.output;
    return job.tile ? tile_path(p, job.tile->index, job.tile->count) : p;
  };
  // (A bounds-only job writes nothing: a farm asks before it makes the output's folder.)
  for (auto [frame, time] : frames) {
    if (job.bounds_only) break;
    try {
      check_output(path_of(frame), {job.model_path});
    } catch (const FileError& e) {
      throw bad(e.what());
    }
  }
  result.region = bake_region(job, tape, object.name, at, frames);
  if (job.bounds_only) return result;
  const Region& region = result.region;

  FrameBase base;
  base.box = region.box();
  base.box.threads = job.threads;
  base.box.cancel = progress.cancel;
  base.at = at;
  base.grids = &grids;
  if (job.tile) {
    const int n[3] = {base.box.nx, base.box.ny, base.box.nz};
    base.tile = tile_box(n, job.tile->index, job.tile->count);
  }
  check_bake_memory(job, base.box, grids, base.tile);
  char geometry[256];
  std::snprintf(geometry, sizeof geometry, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", region.lo[0], region.lo[1],
                region.lo[2], region.hi[0], region.hi[1], region.hi[2]);
  base.metadata = {{"hfx_model", job.model_path.empty() ? tape->source_name : job.model_path},
                   {"hfx_object", object.name},
                   {"hfx_a", join_numbers(a_values)},
                   {"hfx_units", job.units},
                   {"hfx_bbox", geometry},
                   {"hfx_voxel_size", join_numbers({region.h})}};
  // The model's text for the bake id: the program's source, else the compiled tape's listing.
  const std::string model_text = object.program       ? object.program->source().text()
                                 : !job.model_text.empty() ? job.model_text
                                                           : disassemble(*tape);

  const double frames_base = job.box ? 0.0 : kBoundsShare;
  const double share = (1.0 - frames_base) / double(frames.size());
  for (size_t index = 0; index < frames.size(); ++index) {
    auto [frame, time] = frames[index];
    progress.check();
    BakeRequest req = frame_request(job, base, frame, time, model_text);
    req.progress = progress.stage(frames_base + share * double(index), frames_base + share * double(index + 1));
    FrameResult fr;
    fr.frame = frame;
    fr.time = time;
    fr.path = path_of(frame);
    fr.box = req.box;
    // A file that came out of this very bake (renamed into place, so complete) stays.
    if (job.resume && file_bake_id(fr.path) == req.metadata.back().second) {
      result.kept.push_back(fr);
      if (job.on_frame_kept) job.on_frame_kept(fr);
      continue;
    }
    if (job.on_frame_start) job.on_frame_start(index, frames.size(), frame, fr.path);
    fr.stats = bake_vdb(tape, req, fr.path);
    result.frames.push_back(fr);
    if (job.on_frame) job.on_frame(result.frames.back(), result);
  }
  return result;
}

}  // namespace hfx::vdb
