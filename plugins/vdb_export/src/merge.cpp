// Joining a bake's tiles (merge.h): checks that the parts are every tile of one bake, then
// copies each part's leaves and tiles into one tree per grid and writes the file atomically.
#include "hfx/vdb/merge.h"

#include <openvdb/io/File.h>
#include <openvdb/tools/Prune.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <map>
#include <optional>

#include "hfx/atomic_file.h"
#include "vdb_file.h"

namespace hfx::vdb {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

BakeError refused(const std::string& message) { return BakeError("vdb-merge: " + message, BakeError::BadRequest); }

struct Part {
  std::string path;
  int index = 0, count = 0;
  std::string bake_id;
  openvdb::CoordBBox owned;  // the declared range (hfx_tile_owned)
  openvdb::CoordBBox reach;  // what its grids may hold: tile_reach
  std::array<long long, 3> grid{};
  openvdb::MetaMap::Ptr meta;
  openvdb::GridPtrVecPtr grids;
};

std::string meta_string(const openvdb::MetaMap& m, const std::string& key) {
  auto v = m.getMetadata<openvdb::StringMetadata>(key);
  return v ? v->value() : std::string();
}

// "a,b,c,..." -> exactly `count` whole numbers, else none.
std::optional<std::vector<long long>> numbers(const std::string& text, size_t count) {
  std::vector<long long> out;
  size_t at = 0;
  while (at <= text.size()) {
    size_t comma = text.find(',', at);
    std::string item = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    char* end = nullptr;
    long long v = std::strtoll(item.c_str(), &end, 10);
    if (item.empty() || *end) return std::nullopt;
    out.push_back(v);
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  if (out.size() != count) return std::nullopt;
  return out;
}

Part read_part(const std::string& path) {
  Part p;
  p.path = path;
  try {
    openvdb::io::File file(path);
    file.open(/*delayLoad=*/false);
    p.meta = file.getMetadata();
    p.grids = file.getGrids();
    file.close();
  } catch (const openvdb::Exception& e) {
    throw BakeError("vdb-merge: cannot read '" + path + "': " + e.what());
  }
  const openvdb::MetaMap& m = *p.meta;
  const std::string tile = meta_string(m, "hfx_tile");
  if (tile.empty())
    throw refused("'" + path + "' is not a tile of an hfx bake (it has no hfx_tile metadata; tiles are baked with "
                  "hfx vdb --tile i/N)");
  int i = 0, n = 0;
  char extra = 0;
  if (std::sscanf(tile.c_str(), "%d/%d%c", &i, &n, &extra) != 2 || n < 1 || i < 1 || i > n)
    throw refused("'" + path + "': its hfx_tile '" + tile + "' is not i/N");
  p.index = i;
  p.count = n;
  p.bake_id = meta_string(m, "hfx_bake_id");
  if (p.bake_id.empty()) throw refused("'" + path + "' has no hfx_bake_id metadata");
  auto owned = numbers(meta_string(m, "hfx_tile_owned"), 6);
  auto grid = numbers(meta_string(m, "hfx_tile_grid"), 3);
  if (!owned || !grid) throw refused("'" + path + "': its hfx_tile_owned or hfx_tile_grid metadata is malformed");
  const auto& o = *owned;
  p.owned = openvdb::CoordBBox(openvdb::Coord(int(o[0]), int(o[1]), int(o[2])), openvdb::Coord(int(o[3]), int(o[4]), int(o[5])));
  for (int a = 0; a < 3; ++a) p.grid[a] = (*grid)[a];
  if (p.owned.empty()) throw refused("'" + path + "': its owned range is empty");
  TileSpec t;
  int dims[3], lo[3], hi[3];
  for (int a = 0; a < 3; ++a) t.lo[a] = int(o[a]), t.hi[a] = int(o[3 + a]), dims[a] = int(p.grid[a]);
  tile_reach(t, dims, lo, hi);
  p.reach = openvdb::CoordBBox(openvdb::Coord(lo[0], lo[1], lo[2]), openvdb::Coord(hi[0], hi[1], hi[2]));
  return p;
}

// Copies the leaves and the non-background tiles of `src` (a part's grid, which holds data
// only in its owned range) into `dst`. Leaves are whole (ranges are leaf-aligned).
template <class GridT>
void copy_into(GridT& dst, const GridT& src, const Part& part) {
  using TreeT = typename GridT::TreeType;
  using LeafT = typename TreeT::LeafNodeType;
  TreeT& out = dst.tree();
  const auto background = src.tree().background();
  for (auto leaf = src.tree().cbeginLeaf(); leaf; ++leaf) {
    const openvdb::CoordBBox bb = leaf->getNodeBoundingBox();
    if (!part.reach.isInside(bb))
      throw refused("'" + part.path + "': grid '" + src.getName() + "' has voxels outside the tile's owned range");
    if (out.probeConstLeaf(bb.min()))
      throw refused("'" + part.path + "': grid '" + src.getName() + "' overlaps another tile");
    out.addLeaf(new LeafT(*leaf));
  }
  typename TreeT::ValueAllCIter it = src.tree().cbeginValueAll();
  it.setMaxDepth(TreeT::ValueAllCIter::LEAF_DEPTH - 1);  // tiles only: the leaves are copied above
  for (; it; ++it) {
    if (!it.isTileValue()) continue;
    if (!it.isValueOn() && openvdb::math::isExactlyEqual(*it, background)) continue;
    openvdb::CoordBBox bb;
    it.getBoundingBox(bb);
    if (!part.reach.isInside(bb))
      throw refused("'" + part.path + "': grid '" + src.getName() + "' has values outside the tile's owned range");
    out.addTile(it.getLevel(), bb.min(), *it, it.isValueOn());
  }
}

template <class GridT>
openvdb::GridBase::Ptr merge_grid(const std::vector<Part>& parts, size_t g) {
  auto first = openvdb::gridPtrCast<GridT>((*parts[0].grids)[g]);
  typename GridT::Ptr out = first->copyWithNewTree();
  // The part's transform itself: a copy may rebuild the map (the voxel size 1 ulp off).
  out->setTransform(first->transformPtr());
  for (const Part& p : parts) {
    auto src = openvdb::gridPtrCast<GridT>((*p.grids)[g]);
    if (!src) throw refused("'" + p.path + "': grid '" + first->getName() + "' has another type than in '" + parts[0].path + "'");
    if (!openvdb::math::isExactlyEqual(src->background(), first->background()))
      throw refused("'" + p.path + "': grid '" + first->getName() + "' has another background than in '" + parts[0].path + "'");
    if (src->transform() != first->transform())
      throw refused("'" + p.path + "': grid '" + first->getName() + "' has another transform than in '" + parts[0].path + "'");
    copy_into(*out, *src, p);
  }
  // The one-piece bake's trees are pruned (a level set by pruneLevelSet): tiles of a node
  // that the tiles' boundaries cut become one again. Values and states do not change.
  if (out->getGridClass() == openvdb::GRID_LEVEL_SET) openvdb::tools::pruneLevelSet(out->tree());
  else openvdb::tools::prune(out->tree());
  return out;
}

// The parts are the tiles of one bake, each once, their owned ranges disjoint and covering
// the grid, with the same grids: else the error says which parts differ and how. The
// tiles by index.
std::map<int, const Part*> check_one_bake(const std::vector<Part>& parts) {
  const Part& ref = parts[0];
  std::map<int, const Part*> by_index;
  for (const Part& p : parts) {
    if (p.bake_id != ref.bake_id)
      throw refused("'" + p.path + "' is a tile of another bake than '" + ref.path + "' (hfx_bake_id " + p.bake_id +
                    ", not " + ref.bake_id + "): model, object, a[], grid, frame or options differ");
    if (p.count != ref.count)
      throw refused("'" + p.path + "' is tile " + std::to_string(p.index) + "/" + std::to_string(p.count) + " but '" +
                    ref.path + "' is tile " + std::to_string(ref.index) + "/" + std::to_string(ref.count) +
                    ": the parts come from splits into different numbers of tiles");
    auto [it, fresh] = by_index.emplace(p.index, &p);
    if (!fresh)
      throw refused("'" + p.path + "' and '" + it->second->path + "' are both tile " + std::to_string(p.index) + "/" +
                    std::to_string(p.count));
    if (p.grid != ref.grid)
      throw refused("'" + p.path + "' is a tile of another grid than '" + ref.path + "'");
  }
  if (int(parts.size()) != ref.count) {
    std::string missing;
    int n = 0;
    for (int i = 1; i <= ref.count; ++i)
      if (!by_index.count(i)) {
        if (n < 20) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
        ++n;
      }
    if (n > 20) missing += ", ... (" + std::to_string(n) + " in all)";
    throw refused(std::string(n == 1 ? "tile " : "tiles ") + missing + " of " + std::to_string(ref.count) + " " +
                  (n == 1 ? "is" : "are") + " missing (bake " + ref.bake_id + "; given " +
                  std::to_string(parts.size()) + " of " + std::to_string(ref.count) + ")");
  }
  // The owned ranges: disjoint (the same bake id splits the same way) and covering the grid.
  long long volume = 0;
  for (const Part& p : parts) {
    volume += static_cast<long long>(p.owned.volume());
    for (int a = 0; a < 3; ++a)
      if (p.owned.min()[a] < 0 || p.owned.max()[a] >= ref.grid[a])
        throw refused("'" + p.path + "': its owned range is outside the grid");
  }
  for (size_t i = 0; i < parts.size(); ++i)
    for (size_t j = i + 1; j < parts.size(); ++j)
      if (parts[i].owned.hasOverlap(parts[j].owned))
        throw refused("'" + parts[i].path + "' and '" + parts[j].path + "' own overlapping ranges");
  if (volume != ref.grid[0] * ref.grid[1] * ref.grid[2])
    throw refused("the tiles' owned ranges do not cover the grid");
  // The same grids in every part.
  auto names = [](const Part& p) {
    std::string s;
    for (const auto& g : *p.grids) s += (s.empty() ? "" : ", ") + g->getName() + " (" + g->type() + ")";
    return s;
  };
  for (const Part& p : parts)
    if (names(p) != names(ref))
      throw refused("'" + p.path + "' has the grids " + names(p) + " but '" + ref.path + "' has " + names(ref));
  return by_index;
}

}  // namespace

MergeResult merge_tiles(const std::vector<std::string>& paths, const std::string& output, const Progress& progress,
                        bool space_check) {
  auto t0 = Clock::now();
  MergeResult result;
  if (paths.empty()) throw refused("no tiles given; usage: hfx vdb-merge PARTS... -o out.vdb");
  if (output.empty()) throw refused("no output file; add -o out.vdb");
  try {
    check_output(output, paths);
  } catch (const FileError& e) {
    throw refused(e.what());
  }
  openvdb::initialize();
  progress.check();
  std::vector<Part> parts;
  for (size_t i = 0; i < paths.size(); ++i) {
    parts.push_back(read_part(paths[i]));
    progress(0.5 * double(i + 1) / double(paths.size()), "reading");
    progress.check();
  }
  result.read_ms = ms_since(t0);

  const Part& ref = parts[0];
  const std::map<int, const Part*> by_index = check_one_bake(parts);

  // Tiles in index order (the order does not change the result: they are disjoint).
  std::vector<Part> ordered;
  for (auto& [i, p] : by_index) ordered.push_back(*p);
  auto t_merge = Clock::now();
  openvdb::GridPtrVec grids;
  for (size_t g = 0; g < ref.grids->size(); ++g) {
    progress.check();
    const openvdb::GridBase::Ptr& base = (*ref.grids)[g];
    openvdb::GridBase::Ptr merged;
    if (base->isType<openvdb::FloatGrid>()) merged = merge_grid<openvdb::FloatGrid>(ordered, g);
    else if (base->isType<openvdb::Vec3SGrid>()) merged = merge_grid<openvdb::Vec3SGrid>(ordered, g);
    else if (base->isType<openvdb::DoubleGrid>()) merged = merge_grid<openvdb::DoubleGrid>(ordered, g);
    else throw refused("'" + ref.path + "': grid '" + base->getName() + "' has a type hfx does not merge (" + base->type() + ")");
    grids.push_back(merged);
    result.grids.push_back({merged->getName(), merged->type(), long(merged->activeVoxelCount())});
    progress(0.5 + 0.4 * double(g + 1) / double(ref.grids->size()), "merging");
  }
  result.merge_ms = ms_since(t_merge);

  // The file's metadata: the tiles' without the tile keys.
  openvdb::MetaMap meta;
  for (auto it = ref.meta->beginMeta(); it != ref.meta->endMeta(); ++it)
    if (it->first.rfind("hfx_tile", 0) != 0) meta.insertMeta(it->first, *it->second);
  progress.check();
  auto t_write = Clock::now();
  try {
    write_vdb_file(output, openvdb::GridCPtrVec(grids.begin(), grids.end()), meta, progress, space_check);
  } catch (const FileError& e) {
    throw BakeError(std::string("vdb-merge: ") + e.what());
  }
  result.write_ms = ms_since(t_write);
  result.bake_id = ref.bake_id;
  result.tiles = int(parts.size());
  result.total_ms = ms_since(t0);
  progress(1.0, "writing");
  return result;
}

}  // namespace hfx::vdb
