// A whole bake: the level set, the fog volume, the attribute grids on the narrow band, the
// metadata, and the atomic write.
#include "hfx/vdb/bake.h"

#include <openvdb/tools/Prune.h>
#include <openvdb/tree/LeafManager.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <optional>
#include <set>

#include "attributes.h"
#include "hfx/atomic_file.h"
#include "hfx/color.h"
#include "hfx/compile.h"
#include "hfx/version.h"
#include "level_set.h"
#include "vdb_file.h"

namespace hfx::vdb {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Progress shares of the phases: geometry, attributes, writing.
constexpr double kGeometryShare = 0.7, kAttributeShare = 0.25;

// Points of the band less than this deep inside (in voxels) take the attributes of the
// surface point below them, this deep: models often give attributes only where F > 0, and
// a value taken just at F = 0 would flicker between the colour and 0.
constexpr double kInsideDepth = 0.5;

// A tile's halo, in voxels: what the attribute pass reads beyond a leaf (the level set's
// central differences). See bake_in_arena.
constexpr int kTileHalo = 1;

// The request's Progress seen from the phases: fractions made non-decreasing and reported one
// call at a time (the sampler's threads finish blocks in any order); a report from a worker
// thread that finds another one in progress is dropped (the next one carries on).
class Reporter {
 public:
  explicit Reporter(const Progress& p) : p_(p) {}
  bool active() const { return bool(p_.report); }
  void check() const { p_.check(); }
  const std::atomic<bool>* cancel() const { return p_.cancel; }
  void operator()(double f, const char* stage, bool must = false) {
    if (!p_.report) return;
    std::unique_lock lock(mutex_, std::defer_lock);
    if (must) lock.lock();
    else if (!lock.try_lock()) return;
    last_ = std::max(last_, std::clamp(f, 0.0, 1.0));
    p_.report(last_, stage);
  }
  // [0, 1] of a phase as [base, base + share] of the bake.
  std::function<void(double)> phase(double base, double share, const char* stage) {
    if (!p_.report) return {};
    return [this, base, share, stage](double f) { (*this)(base + share * std::clamp(f, 0.0, 1.0), stage); };
  }

 private:
  const Progress& p_;
  std::mutex mutex_;
  double last_ = 0;
};

bool is_color(const GridMap& m, const BakeRequest& req) {
  return m.s.size() == 3 && (m.name == "color" || m.name == req.color_name);
}

void check_request(const Tape& tape, const BakeRequest& req, const std::string& path) {
  try {
    check_output(path);
  } catch (const FileError& e) {
    throw BakeError(e.what());
  }
  if (!req.surface && !req.density && req.maps.empty()) throw BakeError("no grids asked for");
  std::set<std::string> names;
  if (req.surface) names.insert("surface");
  if (req.density) names.insert("density");
  int colors = 0;
  for (const GridMap& m : req.maps) {
    std::string name = is_color(m, req) ? req.color_name : m.name;
    if (name.empty()) throw BakeError("an attribute grid needs a name");
    if (m.s.size() != 1 && m.s.size() != 3)
      throw BakeError("grid '" + name + "': map one attribute (a float grid) or three (a vector grid), not " +
                      std::to_string(m.s.size()));
    for (int s : m.s)
      if (s < 0 || s >= tape.s_dim)
        throw BakeError("grid '" + name + "': s[" + std::to_string(s + 1) + "] does not exist; object '" +
                        tape.object_name + "' has " +
                        (tape.s_dim ? "s[1.." + std::to_string(tape.s_dim) + "]" : std::string("no attributes")));
    if (!names.insert(name).second)
      throw BakeError("two grids are named '" + name + "'; give each --map a different name");
    colors += is_color(m, req);
  }
  if (colors > 1) throw BakeError("more than one colour grid; map s[] to 'color' once");
  if (!(req.half_width >= 1 && req.half_width <= 100)) throw BakeError("the narrow band's half width must be 1..100 voxels");
  if (req.tile && req.eikonal)
    throw BakeError("an Eikonal bake cannot be tiled (fast sweeping is not local to a tile)", BakeError::BadRequest);
  if (req.tile && (req.tile->count < 1 || req.tile->index < 1 || req.tile->index > req.tile->count))
    throw BakeError("tile " + std::to_string(req.tile->index) + "/" + std::to_string(req.tile->count) +
                    " does not exist", BakeError::BadRequest);
}

// The attribute grids: every active voxel of the band gets the attributes of its own point
// when it is well inside, else of the surface point below it (projected along the level
// set's gradient, kInsideDepth voxels deep). Leaves run in parallel; each writes only its
// own leaf of each output grid (their topology is the band's, made before).
struct AttributeGrids {
  std::vector<openvdb::FloatGrid::Ptr> floats;  // per map (nullptr for vector maps)
  std::vector<openvdb::Vec3SGrid::Ptr> vectors;
  long points = 0, errors = 0;
};

// The points of one leaf: where its attributes are evaluated, and their cube.
struct LeafPoints {
  std::vector<double> xyz;
  std::vector<openvdb::Index> offsets;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
};

// A grid per map with the level set's topology: float for one attribute, vec3 for three.
void make_attribute_grids(const BakeRequest& req, const openvdb::FloatGrid& surface, AttributeGrids& out) {
  for (const GridMap& m : req.maps) {
    if (m.s.size() == 1) {
      auto g = openvdb::FloatGrid::create(0.0f);
      g->setTree(std::make_shared<openvdb::FloatTree>(surface.tree(), 0.0f, openvdb::TopologyCopy()));
      out.floats.push_back(g);
      out.vectors.push_back(nullptr);
    } else {
      auto g = openvdb::Vec3SGrid::create(openvdb::Vec3s(0));
      g->setTree(std::make_shared<openvdb::Vec3STree>(surface.tree(), openvdb::Vec3s(0), openvdb::TopologyCopy()));
      out.floats.push_back(nullptr);
      out.vectors.push_back(g);
    }
  }
}

// The points of a leaf's active voxels where attributes are evaluated: a voxel near the
// surface moves along the level set's normal to kInsideDepth voxels inside.
template <class Accessor>
void gather_leaf_points(const openvdb::FloatTree::LeafNodeType& leaf, Accessor& acc,
                        const openvdb::math::Transform& xform, double h, LeafPoints& lp) {
  for (auto it = leaf.cbeginValueOn(); it; ++it) {
    const openvdb::Coord ijk = it.getCoord();
    openvdb::Vec3d p = xform.indexToWorld(ijk);
    const double d = *it;
    if (d > -kInsideDepth * h) {
      // Central differences of the level set: its gradient is the outward normal.
      openvdb::Vec3d g(acc.getValue(ijk.offsetBy(1, 0, 0)) - acc.getValue(ijk.offsetBy(-1, 0, 0)),
                       acc.getValue(ijk.offsetBy(0, 1, 0)) - acc.getValue(ijk.offsetBy(0, -1, 0)),
                       acc.getValue(ijk.offsetBy(0, 0, 1)) - acc.getValue(ijk.offsetBy(0, 0, -1)));
      const double len = g.length();
      if (len > 1e-12) p -= g * ((d + kInsideDepth * h) / len);
    }
    for (int a = 0; a < 3; ++a) {
      lp.xyz.push_back(p[a]);
      lp.lo[a] = std::min(lp.lo[a], p[a]);
      lp.hi[a] = std::max(lp.hi[a], p[a]);
    }
    lp.offsets.push_back(it.pos());
  }
}

// The attribute pass over the level set's leaves, in groups of consecutive leaves
// (neighbours in the tree's order): the whole tape is interval-evaluated once for a
// group's cube, each leaf's tape is pruned from that one.
struct AttributePass {
  static constexpr size_t kGroup = 16;
  struct Scratch {
    explicit Scratch(AttributePoints p) : points(std::move(p)) {}
    AttributePoints points;
    std::vector<LeafPoints> group;
    std::vector<float> values, rgb;
    std::vector<uint8_t> error;
  };

  const BakeRequest& req;
  const openvdb::FloatGrid& surface;
  const hfx::color::Converter* to_target;
  const std::function<void(double)>& progress;
  const std::atomic<bool>* cancel;
  const openvdb::CoordBBox* owned;
  std::vector<int> wanted;  // every attribute any map wants, evaluated once per point
  AttributeGrids& out;
  openvdb::tree::LeafManager<const openvdb::FloatTree> leaves{surface.tree()};
  std::atomic<long> points{0}, errors{0};
  std::atomic<size_t> leaves_done{0};

  size_t column(int s) const { return size_t(std::find(wanted.begin(), wanted.end(), s) - wanted.begin()); }
  void check_cancel() const {
    if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
  }

  // Gathers the group's points; false when it has none.
  bool gather_group(Scratch& w, size_t first, size_t last, double glo[3], double ghi[3]) {
    auto acc = surface.getConstUnsafeAccessor();
    for (size_t li = first; li != last; ++li) {
      check_cancel();  // one leaf is at most 512 points: checked this often, a cancel stops at once
      const openvdb::FloatTree::LeafNodeType& leaf = leaves.leaf(li);
      LeafPoints& lp = w.group[li - first];
      lp.xyz.clear();
      lp.offsets.clear();
      for (int a = 0; a < 3; ++a) lp.lo[a] = INFINITY, lp.hi[a] = -INFINITY;
      // A tile's halo leaves are clipped off before writing: no attributes for them.
      if (owned && !owned->isInside(leaf.origin())) continue;
      gather_leaf_points(leaf, acc, surface.transform(), surface.voxelSize()[0], lp);
      for (int a = 0; a < 3; ++a) glo[a] = std::min(glo[a], lp.lo[a]), ghi[a] = std::max(ghi[a], lp.hi[a]);
    }
    return glo[0] <= ghi[0];
  }

  // The leaf's values into every map's grid (colours converted, never NaN).
  void write_maps(Scratch& w, const openvdb::FloatTree::LeafNodeType& leaf, const LeafPoints& lp, size_t n) {
    const size_t k = wanted.size();
    for (size_t mi = 0; mi < req.maps.size(); ++mi) {
      const GridMap& m = req.maps[mi];
      if (out.floats[mi]) {
        auto* dst = out.floats[mi]->tree().probeLeaf(leaf.origin());
        const size_t c = column(m.s[0]);
        for (size_t q = 0; q < n; ++q) dst->setValueOnly(lp.offsets[q], w.values[q * k + c]);
        continue;
      }
      w.rgb.resize(n * 3);
      const size_t c0 = column(m.s[0]), c1 = column(m.s[1]), c2 = column(m.s[2]);
      for (size_t q = 0; q < n; ++q) {
        w.rgb[q * 3] = w.values[q * k + c0];
        w.rgb[q * 3 + 1] = w.values[q * k + c1];
        w.rgb[q * 3 + 2] = w.values[q * k + c2];
      }
      if (is_color(m, req) && to_target && !to_target->is_noop()) to_target->apply(w.rgb.data(), n);
      auto* dst = out.vectors[mi]->tree().probeLeaf(leaf.origin());
      for (size_t q = 0; q < n; ++q) {
        openvdb::Vec3s v(w.rgb[q * 3], w.rgb[q * 3 + 1], w.rgb[q * 3 + 2]);
        for (int a = 0; a < 3; ++a)
          if (!std::isfinite(v[a])) v[a] = 0;  // a conversion can overflow: still no NaN
        dst->setValueOnly(lp.offsets[q], v);
      }
    }
  }

  void run_group(Scratch& w, size_t gi) {
    const size_t leaf_count = leaves.leafCount();
    const size_t first = gi * kGroup, last = std::min(first + kGroup, leaf_count);
    double glo[3] = {INFINITY, INFINITY, INFINITY}, ghi[3] = {-INFINITY, -INFINITY, -INFINITY};
    if (!gather_group(w, first, last, glo, ghi)) {
      leaves_done += last - first;
      return;
    }
    w.points.narrow(glo, ghi);
    for (size_t li = first; li != last; ++li) {
      check_cancel();
      const LeafPoints& lp = w.group[li - first];
      const size_t n = lp.offsets.size();
      if (n == 0) {
        ++leaves_done;
        continue;
      }
      w.values.resize(n * wanted.size());
      w.error.resize(n);
      errors += w.points.eval(n, lp.xyz.data(), lp.lo, lp.hi, w.values.data(), w.error.data());
      points += static_cast<long>(n);
      write_maps(w, leaves.leaf(li), lp, n);
      if (progress) progress(double(++leaves_done) / double(leaf_count));
    }
  }

  void run(const std::shared_ptr<const Tape>& tape) {
    tbb::enumerable_thread_specific<Scratch> scratch([&] { return Scratch(AttributePoints(tape, req.box, wanted)); });
    const size_t group_count = (leaves.leafCount() + kGroup - 1) / kGroup;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, group_count), [&](const tbb::blocked_range<size_t>& range) {
      Scratch& w = scratch.local();
      w.group.resize(kGroup);
      for (size_t gi = range.begin(); gi != range.end(); ++gi) run_group(w, gi);
    });
  }
};

AttributeGrids bake_attributes(const std::shared_ptr<const Tape>& tape, const BakeRequest& req,
                               const openvdb::FloatGrid& surface, const hfx::color::Converter* to_target,
                               const std::function<void(double)>& progress, const std::atomic<bool>* cancel,
                               const openvdb::CoordBBox* owned) {
  AttributeGrids out;
  std::vector<int> wanted;
  for (const GridMap& m : req.maps)
    for (int s : m.s)
      if (std::find(wanted.begin(), wanted.end(), s) == wanted.end()) wanted.push_back(s);
  make_attribute_grids(req, surface, out);
  AttributePass pass{req, surface, to_target, progress, cancel, owned, std::move(wanted), out};
  pass.run(tape);
  out.points = pass.points;
  out.errors = pass.errors;
  return out;
}

// The fog volume of a level set: 0 outside (inactive), -d / half width inside (active, about
// 1 deep inside, in tiles); the voxels' arithmetic of openvdb::tools::sdfToFogVolume, but its
// ramp is always the band's half width: sdfToFogVolume ramps down to the grid's lowest
// value, which is -half width wherever the object is thicker than the band but depends on
// the whole grid, so that a tile of a bake (TileSpec) would get another ramp.
openvdb::FloatGrid::Ptr fog_volume(const openvdb::FloatGrid& surface) {
  openvdb::FloatGrid::Ptr fog = surface.deepCopy();
  openvdb::FloatTree& tree = fog->tree();
  const float cutoff = -std::fabs(surface.background());
  // Divided, not multiplied by 1 / cutoff: the deep inside (-half width) is exactly 1.
  auto ramp = [cutoff](float d) { return d > 0.0f ? 0.0f : std::min(1.0f, d / cutoff); };
  openvdb::tree::LeafManager<openvdb::FloatTree> leaves(tree);
  leaves.foreach([ramp](openvdb::FloatTree::LeafNodeType& leaf, size_t) {
    leaf.setValuesOff();
    float* v = leaf.buffer().data();
    for (openvdb::Index i = 0; i < openvdb::FloatTree::LeafNodeType::SIZE; ++i) {
      v[i] = ramp(v[i]);
      if (v[i] > 0.0f) leaf.setValueOn(i);
    }
  });
  openvdb::FloatTree::ValueAllIter it = tree.beginValueAll();
  it.setMaxDepth(openvdb::FloatTree::ValueAllIter::LEAF_DEPTH - 1);  // the tiles
  for (; it; ++it) {
    // Tiles as voxels (a tile and a leaf of its value give the same fog, whatever the tree's
    // structure; an inside tile -half width gives 1).
    if (!it.isTileValue()) continue;
    const float v = ramp(*it);
    it.setValue(v);
    it.setActiveState(v > 0.0f);
  }
  // Every +width value (voxels and tiles) is 0 now: the background too.
  tree.root().setBackground(0.0f, /*updateChildNodes=*/false);
  openvdb::tools::prune(tree);
  return fog;
}

template <class GridT>
void describe(GridT& grid, const BakeRequest& req) {
  for (const auto& [key, value] : req.metadata) grid.insertMeta(key, openvdb::StringMetadata(value));
  if (req.half) grid.setSaveFloatAsHalf(true);
}

// The OCIO conversion of the colour maps (none without one).
std::optional<hfx::color::Converter> target_converter(const BakeRequest& req) {
  for (const GridMap& m : req.maps)
    if (is_color(m, req)) {
      try {
        return hfx::color::Config::load(req.ocio_config).converter(req.color_from, req.color_to);
      } catch (const hfx::color::ColorError& e) {
        throw BakeError(e.what());
      }
    }
  return std::nullopt;
}

// A tile: the sampler visits the owned range and its halo only (the whole grid's octree, so
// every block is the one-piece bake's block). The level set's leaves need no halo (each is
// made from its own block and that block's sampled apron); the attribute extension reads the
// level set one voxel beyond a leaf (central differences), so the halo is kTileHalo voxels,
// which the sampler rounds up to the whole leaves around the range. Returns the owned voxels.
openvdb::CoordBBox restrict_to_tile(const TileSpec& t, BoxRequest& box) {
  const int n[3] = {box.nx, box.ny, box.nz};
  for (int a = 0; a < 3; ++a) {
    if (t.lo[a] < 0 || t.hi[a] < t.lo[a] || t.hi[a] >= n[a])
      throw BakeError("tile " + std::to_string(t.index) + "/" + std::to_string(t.count) +
                      ": its owned range is not inside the grid", BakeError::BadRequest);
    box.region_lo[a] = std::max(0, t.lo[a] - kTileHalo);
    box.region_hi[a] = std::min(n[a], t.hi[a] + 1 + kTileHalo);
  }
  int lo[3], hi[3];
  tile_reach(t, n, lo, hi);
  return openvdb::CoordBBox(openvdb::Coord(lo[0], lo[1], lo[2]), openvdb::Coord(hi[0], hi[1], hi[2]));
}

// A bake without surface voxels is an error unless allowed: says why there are none.
void require_surface(const BakeStats& stats, const BakeRequest& req, const Tape& tape) {
  if (stats.surface_voxels != 0 || req.allow_empty) return;
  const double points = double(req.box.nx) * req.box.ny * req.box.nz;
  if (stats.sample.inside == 0)
    throw BakeError("object '" + tape.object_name +
                    "' has no point inside the box (F <= 0 everywhere): give a box around it (--bbox)");
  if (double(stats.sample.inside) >= points)
    throw BakeError("the box lies entirely inside object '" + tape.object_name +
                    "' (F > 0 everywhere): give a larger box (--bbox)");
  throw BakeError("object '" + tape.object_name + "' has no surface the grid resolves: use a smaller voxel size");
}

// The attribute grids named, placed and described, appended to `grids` in the maps' order.
void add_attribute_grids(AttributeGrids& attrs, const BakeRequest& req, const openvdb::math::Transform::Ptr& xform,
                         openvdb::GridPtrVec& grids, BakeStats& stats) {
  for (size_t mi = 0; mi < req.maps.size(); ++mi) {
    const GridMap& m = req.maps[mi];
    if (attrs.floats[mi]) {
      auto& g = *attrs.floats[mi];
      g.setName(m.name);
      g.setTransform(xform);
      describe(g, req);
      grids.push_back(attrs.floats[mi]);
      stats.grids.push_back({m.name, "float", long(g.activeVoxelCount())});
    } else {
      auto& g = *attrs.vectors[mi];
      const bool colour = is_color(m, req);
      g.setName(colour ? req.color_name : m.name);
      g.setTransform(xform);
      g.setVectorType(openvdb::VEC_INVARIANT);
      describe(g, req);
      if (colour) g.insertMeta("hfx_colorspace", openvdb::StringMetadata(req.color_to));
      grids.push_back(attrs.vectors[mi]);
      stats.grids.push_back({g.getName(), "vec3f", long(g.activeVoxelCount())});
    }
  }
}

// The density (fog) and surface grids, put before the attributes.
void add_geometry_grids(const openvdb::FloatGrid::Ptr& surface, const BakeRequest& req, openvdb::GridPtrVec& grids,
                        BakeStats& stats) {
  if (req.density) {
    openvdb::FloatGrid::Ptr fog = fog_volume(*surface);
    fog->setName("density");
    fog->setGridClass(openvdb::GRID_FOG_VOLUME);
    fog->setTransform(surface->transformPtr());
    describe(*fog, req);
    grids.insert(grids.begin(), fog);
    stats.grids.insert(stats.grids.begin(), {"density", "fog", long(fog->activeVoxelCount())});
  }
  if (req.surface) {
    describe(*surface, req);
    grids.insert(grids.begin(), surface);
    stats.grids.insert(stats.grids.begin(), {"surface", "level set", stats.surface_voxels});
  }
}

// The file's metadata: the request's, the version, and a tile's keys (merge.h).
openvdb::MetaMap file_metadata(const BakeRequest& req) {
  openvdb::MetaMap file_meta;
  for (const auto& [key, value] : req.metadata) file_meta.insertMeta(key, openvdb::StringMetadata(value));
  file_meta.insertMeta("hfx_version", openvdb::StringMetadata(HFX_VERSION_STRING));
  if (req.tile) {
    // The tile keys (the file's only): which tile, what it owns, of which grid.
    const TileSpec& t = *req.tile;
    auto triple = [](int a, int b, int c) {
      return std::to_string(a) + "," + std::to_string(b) + "," + std::to_string(c);
    };
    file_meta.insertMeta("hfx_tile", openvdb::StringMetadata(std::to_string(t.index) + "/" + std::to_string(t.count)));
    file_meta.insertMeta("hfx_tile_owned", openvdb::StringMetadata(triple(t.lo[0], t.lo[1], t.lo[2]) + "," +
                                                                   triple(t.hi[0], t.hi[1], t.hi[2])));
    file_meta.insertMeta("hfx_tile_grid", openvdb::StringMetadata(triple(req.box.nx, req.box.ny, req.box.nz)));
    file_meta.insertMeta("hfx_tile_alignment", openvdb::StringMetadata(std::to_string(t.alignment)));
  }
  return file_meta;
}

// The bake's phases: the level set of F, the attribute grids on its band, a tile's clip, the
// density and surface grids, the file.
BakeStats bake_in_arena(const std::shared_ptr<const Tape>& tape, const BakeRequest& req, const std::string& path,
                        Clock::time_point t0) {
  const std::optional<hfx::color::Converter> to_target = target_converter(req);
  Reporter progress(req.progress);
  progress(0, "sampling", true);
  BoxRequest box = req.box;
  box.cancel = req.progress.cancel;
  std::optional<openvdb::CoordBBox> owned;
  if (req.tile) owned = restrict_to_tile(*req.tile, box);

  BakeStats stats;
  openvdb::GridPtrVec grids;
  LevelSetStats ls;
  openvdb::FloatGrid::Ptr surface;
  try {
    // The level set reads F alone: the attribute code (often most of a textured model's
    // tape) runs only in the attribute pass, on the band's voxels.
    surface = bake_level_set(geometry_tape(tape), box, req.half_width, &ls, progress.phase(0, kGeometryShare, "sampling"),
                             req.eikonal ? Redistance::Eikonal : Redistance::FirstOrder);
  } catch (const std::invalid_argument& e) {
    throw BakeError(e.what());
  }
  stats.sample = ls.sample.stats;
  stats.first_error = ls.sample.first_error;
  stats.first_error_loc = ls.sample.first_error_loc;
  stats.surface_voxels = ls.active_voxels;
  stats.sample_ms = ls.fill_ms;
  stats.rebuild_ms = ls.rebuild_ms;
  require_surface(stats, req, *tape);

  progress.check();
  auto t_attr = Clock::now();
  if (!req.maps.empty()) {
    AttributeGrids attrs =
        bake_attributes(tape, req, *surface, to_target ? &*to_target : nullptr,
                        progress.phase(kGeometryShare, kAttributeShare, "attributes"), req.progress.cancel,
                        owned ? &*owned : nullptr);
    stats.attribute_points = attrs.points;
    stats.attribute_errors = attrs.errors;
    add_attribute_grids(attrs, req, surface->transformPtr(), grids, stats);
  }
  stats.attribute_ms = ms_since(t_attr);
  progress.check();
  if (owned) {
    // Only the voxels the tile owns are written: the halo goes (it becomes background).
    surface->clip(*owned);
    for (auto& g : grids) g->clip(*owned);
    stats.surface_voxels = static_cast<long>(surface->activeVoxelCount());
    for (GridSummary& g : stats.grids) g.active_voxels = long(surface->activeVoxelCount());
  }
  add_geometry_grids(surface, req, grids, stats);

  progress.check();
  progress(kGeometryShare + kAttributeShare, "writing", true);
  auto t_write = Clock::now();
  const openvdb::MetaMap file_meta = file_metadata(req);
  for (auto& g : grids) g->insertMeta("hfx_version", openvdb::StringMetadata(HFX_VERSION_STRING));
  try {
    write_vdb_file(path, openvdb::GridCPtrVec(grids.begin(), grids.end()), file_meta, req.progress, req.space_check);
  } catch (const FileError& e) {
    throw BakeError(e.what());
  }
  stats.write_ms = ms_since(t_write);
  progress(1.0, "writing", true);
  stats.total_ms = ms_since(t0);
  return stats;
}

}  // namespace

BakeStats bake_vdb(const std::shared_ptr<const Tape>& tape, const BakeRequest& req, const std::string& path) {
  auto t0 = Clock::now();
  if (!tape) throw BakeError("no compiled object to bake");
  check_request(*tape, req, path);
  req.progress.check();
  openvdb::initialize();
  // Every parallel phase runs on an arena of the bake's own (the sampler makes its own too):
  // a host's other threads are not limited by it, as a process-wide global_control would.
  const int threads = req.box.threads > 0 ? req.box.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  return arena.execute([&] { return bake_in_arena(tape, req, path, t0); });
}

}  // namespace hfx::vdb
