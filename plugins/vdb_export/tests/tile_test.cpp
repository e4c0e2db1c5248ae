// Tiles of a bake (BakeJob::tile, tile_box) and their merge (merge.h): tiles partition the
// grid near-cubically on internal-node boundaries; 2, 3 and 8 tiles of a textured model and of
// a geometry-only model, merged, equal the one-piece bake exactly (every grid: active voxels,
// values, states, inactive values, background, transform, metadata; the file's metadata); a
// tiled frame sequence merges per frame; parts of another bake, duplicates, a missing tile and
// mixed counts are refused, naming the file.
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>
#include <openvdb/io/File.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include <unistd.h>

#include "hfx/vdb/job.h"
#include "hfx/vdb/merge.h"

namespace hfx::vdb {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("hfx_tile_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

struct Read {
  openvdb::MetaMap::Ptr meta;
  openvdb::GridPtrVecPtr grids;
};
Read read(const std::string& path) {
  openvdb::initialize();
  openvdb::io::File f(path);
  f.open(false);
  Read r{f.getMetadata(), f.getGrids()};
  f.close();
  return r;
}

std::map<std::string, std::string> strings(const openvdb::MetaMap& m) {
  std::map<std::string, std::string> out;
  for (auto it = m.beginMeta(); it != m.endMeta(); ++it) out[it->first] = it->second->str();
  return out;
}

template <class T>
bool same(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;  // bit for bit (0 and -0 differ)
}

// Every voxel of every leaf (active or not) and every tile of `a` is in `b`, the same.
template <class GridT>
void contained(const GridT& a, const GridT& b, const std::string& what) {
  auto acc = b.getConstAccessor();
  long checked = 0, bad = 0;
  for (auto leaf = a.tree().cbeginLeaf(); leaf; ++leaf)
    for (auto it = leaf->cbeginValueAll(); it; ++it) {
      const openvdb::Coord c = it.getCoord();
      ++checked;
      if (!same(acc.getValue(c), *it) || acc.isValueOn(c) != it.isValueOn()) {
        if (++bad <= 3) ADD_FAILURE() << what << ": voxel " << c << " differs: " << *it << (it.isValueOn() ? " on" : " off") << " vs " << acc.getValue(c) << (acc.isValueOn(c) ? " on" : " off");
      }
    }
  typename GridT::TreeType::ValueAllCIter it = a.tree().cbeginValueAll();
  it.setMaxDepth(GridT::TreeType::ValueAllCIter::LEAF_DEPTH - 1);
  for (; it; ++it) {
    if (!it.isTileValue()) continue;
    openvdb::CoordBBox bb;
    it.getBoundingBox(bb);
    for (const openvdb::Coord& c : {bb.min(), bb.max(), (bb.min() + bb.max()) >> 1, openvdb::Coord(bb.min().x(), bb.max().y(), bb.min().z())}) {
      ++checked;
      if (!same(acc.getValue(c), *it) || acc.isValueOn(c) != it.isValueOn()) {
        if (++bad <= 3) ADD_FAILURE() << what << ": tile at " << c << " differs";
      }
    }
  }
  EXPECT_EQ(bad, 0) << what << " (" << checked << " checked)";
}

template <class GridT>
void equal_grids(const openvdb::GridBase::Ptr& ga, const openvdb::GridBase::Ptr& gb, const std::string& what) {
  auto a = openvdb::gridPtrCast<GridT>(ga), b = openvdb::gridPtrCast<GridT>(gb);
  ASSERT_TRUE(a && b) << what;
  EXPECT_TRUE(same(a->background(), b->background())) << what;
  EXPECT_EQ(a->activeVoxelCount(), b->activeVoxelCount()) << what;
  contained(*a, *b, what + " (one piece in merged)");
  contained(*b, *a, what + " (merged in one piece)");
}

// The merged file equals the one-piece bake: the same grids in the same order, each equal.
void expect_same_bake(const std::string& one, const std::string& merged) {
  Read a = read(one), b = read(merged);
  EXPECT_EQ(strings(*a.meta), strings(*b.meta)) << merged;
  ASSERT_EQ(a.grids->size(), b.grids->size());
  for (size_t g = 0; g < a.grids->size(); ++g) {
    const auto& ga = (*a.grids)[g];
    const auto& gb = (*b.grids)[g];
    const std::string what = merged + ": " + ga->getName();
    EXPECT_EQ(ga->getName(), gb->getName());
    EXPECT_EQ(ga->type(), gb->type()) << what;
    EXPECT_EQ(ga->getGridClass(), gb->getGridClass()) << what;
    EXPECT_TRUE(ga->transform() == gb->transform()) << what;
    EXPECT_EQ(ga->transform().mapType(), gb->transform().mapType()) << what;
    for (const openvdb::Vec3d& p : {openvdb::Vec3d(0, 0, 0), openvdb::Vec3d(1, 2, 3), openvdb::Vec3d(-7, 100, 31)})
      EXPECT_TRUE(same(ga->transform().indexToWorld(p), gb->transform().indexToWorld(p))) << what << " at " << p;
    EXPECT_TRUE(same(ga->transform().voxelSize(), gb->transform().voxelSize())) << what;
    EXPECT_EQ(strings(*ga), strings(*gb)) << what;
    EXPECT_GT(ga->activeVoxelCount(), 0) << what;
    if (ga->isType<openvdb::FloatGrid>()) equal_grids<openvdb::FloatGrid>(ga, gb, what);
    else if (ga->isType<openvdb::Vec3SGrid>()) equal_grids<openvdb::Vec3SGrid>(ga, gb, what);
    else ADD_FAILURE() << what << ": type " << ga->type();
  }
}

BakeJob job_of(const std::string& model, const std::string& output) {
  BakeJob job;
  job.model_path = std::string(HFX_SOURCE_DIR) + "/examples/" + model;
  job.output = output;
  job.threads = 2;
  return job;
}

std::vector<std::string> bake_tiles(BakeJob job, int count) {
  std::vector<std::string> parts;
  for (int i = 1; i <= count; ++i) {
    job.tile = Tile{i, count};
    BakeJobResult r = bake(job);
    for (const FrameResult& f : r.frames) parts.push_back(f.path);
  }
  return parts;
}

std::string message_of(const std::vector<std::string>& parts, const std::string& out) {
  try {
    merge_tiles(parts, out);
  } catch (const BakeError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Tiles, PartitionTheGridNearCubicallyOnNodeBoundaries) {
  const int n[3] = {300, 520, 260};
  for (int count : {1, 2, 3, 5, 8, 16}) {
    long long volume = 0;
    std::vector<TileSpec> tiles;
    for (int i = 1; i <= count; ++i) {
      TileSpec t = tile_box(n, i, count);
      EXPECT_EQ(t.alignment, 128) << count;
      for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(t.lo[a] % 128, 0);
        EXPECT_TRUE(t.hi[a] + 1 == n[a] || (t.hi[a] + 1) % 128 == 0);
      }
      volume += (long long)(t.hi[0] - t.lo[0] + 1) * (t.hi[1] - t.lo[1] + 1) * (t.hi[2] - t.lo[2] + 1);
      for (const TileSpec& o : tiles) {
        bool overlap = true;
        for (int a = 0; a < 3; ++a) overlap = overlap && t.lo[a] <= o.hi[a] && o.lo[a] <= t.hi[a];
        EXPECT_FALSE(overlap) << i << " of " << count;
      }
      tiles.push_back(t);
    }
    EXPECT_EQ(volume, (long long)n[0] * n[1] * n[2]) << count;
  }
  // Two tiles split the longest axis (y).
  TileSpec t = tile_box(n, 1, 2);
  EXPECT_EQ(t.lo[1], 0);
  EXPECT_EQ(t.hi[1], 383);  // 5 nodes of 128 along y: 3 and 2
  EXPECT_EQ(t.hi[0], 299);
  // A small grid: finer alignment, down to a leaf; too small: an error.
  const int small[3] = {40, 40, 40};
  EXPECT_EQ(tile_box(small, 1, 8).alignment, 32);
  EXPECT_EQ(tile_box(small, 1, 64).alignment, 8);
  EXPECT_THROW(tile_box(small, 1, 200), BakeError);
  EXPECT_THROW(tile_box(small, 0, 2), BakeError);
  EXPECT_EQ(tile_path("out/a.0007.vdb", 3, 16), "out/a.0007.tile03of16.vdb");
  EXPECT_EQ(tile_path("out/a", 2, 2), "out/a.tile2of2");
}

TEST(Tiles, TexturedModelMergesToTheOnePieceBake) {
  TempDir dir;
  BakeJob job = job_of("paper_fig8_textured_union.hf", dir / "fig8.vdb");
  job.box = std::array<double, 6>{-7, -11, -6, 10, 11, 7};
  job.res = 96;
  job.maps = {{"color", {0, 1, 2}}, {"opacity", {3}}};
  bake(job);
  for (int count : {2, 3, 8}) {
    BakeJob tiled = job;
    tiled.output = dir / "part.vdb";
    std::vector<std::string> parts = bake_tiles(tiled, count);
    ASSERT_EQ(parts.size(), size_t(count));
    Read p = read(parts[0]);
    EXPECT_EQ(strings(*p.meta).at("hfx_tile"), "1/" + std::to_string(count));
    EXPECT_EQ(strings(*p.meta).at("hfx_bake_id"), strings(*read(job.output).meta).at("hfx_bake_id"));
    const std::string merged = dir / ("merged" + std::to_string(count) + ".vdb");
    MergeResult r = merge_tiles(parts, merged);
    EXPECT_EQ(r.tiles, count);
    expect_same_bake(job.output, merged);
  }
}

TEST(Tiles, GeometryOnlyModelMergesOnInternalNodes) {
  TempDir dir;
  BakeJob job = job_of("drilled_block.hf", dir / "block.vdb");
  job.box = std::array<double, 6>{-1.2, -1.2, -1.2, 1.2, 1.2, 1.9};
  job.res = 300;
  bake(job);
  for (int count : {2, 3, 8}) {
    BakeJob tiled = job;
    tiled.output = dir / "part.vdb";
    std::vector<std::string> parts = bake_tiles(tiled, count);
    EXPECT_EQ(strings(*read(parts[0]).meta).at("hfx_tile_alignment"), "128");
    const std::string merged = dir / ("merged" + std::to_string(count) + ".vdb");
    merge_tiles(parts, merged);
    expect_same_bake(job.output, merged);
  }
}

TEST(Tiles, FrameSequenceMergesPerFrame) {
  TempDir dir;
  BakeJob job = job_of("sphere_to_torus.hf", dir / "morph_##.vdb");
  job.box = std::array<double, 6>{-1.2, -1.2, -1.2, 1.2, 1.2, 1.2};
  job.res = 64;
  job.frames = FrameRange{1, 3, 0.0, 1.0};
  job.half = true;
  bake(job);
  BakeJob tiled = job;
  tiled.output = dir / "part_##.vdb";
  std::vector<std::string> parts = bake_tiles(tiled, 3);
  ASSERT_EQ(parts.size(), 9u);
  EXPECT_TRUE(fs::exists(dir / "part_02.tile3of3.vdb"));
  for (int f = 1; f <= 3; ++f) {
    const std::string n = "0" + std::to_string(f);
    std::vector<std::string> frame_parts;
    for (int i = 1; i <= 3; ++i) frame_parts.push_back(dir / ("part_" + n + ".tile" + std::to_string(i) + "of3.vdb"));
    merge_tiles(frame_parts, dir / ("merged_" + n + ".vdb"));
    expect_same_bake(dir / ("morph_" + n + ".vdb"), dir / ("merged_" + n + ".vdb"));
  }
  // Tiles of two frames are two bakes.
  const std::string mixed = message_of({dir / "part_01.tile1of3.vdb", dir / "part_02.tile2of3.vdb",
                                        dir / "part_01.tile3of3.vdb"}, dir / "x.vdb");
  EXPECT_NE(mixed.find("part_02.tile2of3.vdb' is a tile of another bake"), std::string::npos) << mixed;
}

TEST(Tiles, MergeRefusesPartsThatAreNotOneWholeBake) {
  TempDir dir;
  BakeJob job = job_of("drilled_block.hf", dir / "a.vdb");
  job.box = std::array<double, 6>{-1.2, -1.2, -1.2, 1.2, 1.2, 1.9};
  job.res = 60;
  std::vector<std::string> a = bake_tiles(job, 3);
  job.output = dir / "b.vdb";
  job.band = 4;  // another bake
  std::vector<std::string> b = bake_tiles(job, 3);
  job.band = 3;
  job.output = dir / "c.vdb";
  std::vector<std::string> c2 = bake_tiles(job, 2);
  const std::string out = dir / "out.vdb";

  std::string m = message_of({a[0], b[1], a[2]}, out);
  EXPECT_NE(m.find("'" + b[1] + "' is a tile of another bake than '" + a[0] + "'"), std::string::npos) << m;
  m = message_of({a[0], a[2]}, out);
  EXPECT_NE(m.find("tile 2 of 3 is missing"), std::string::npos) << m;
  m = message_of({a[1]}, out);
  EXPECT_NE(m.find("tiles 1, 3 of 3 are missing"), std::string::npos) << m;
  m = message_of({a[0], a[1], a[1]}, out);
  EXPECT_NE(m.find("are both tile 2/3"), std::string::npos) << m;
  m = message_of({a[0], a[1], c2[1]}, out);
  EXPECT_NE(m.find("'" + c2[1] + "' is tile 2/2 but"), std::string::npos) << m;
  // A one-piece bake is no tile.
  job.tile.reset();
  job.output = dir / "whole.vdb";
  bake(job);
  m = message_of({a[0], a[1], job.output}, out);
  EXPECT_NE(m.find("'" + job.output + "' is not a tile"), std::string::npos) << m;
  m = message_of({dir / "nothing.vdb"}, out);
  EXPECT_NE(m.find("cannot read '" + dir / "nothing.vdb" + "'"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(out));
  // Merged, the same parts are fine.
  merge_tiles(a, out);
  expect_same_bake(job.output, out);
  // Eikonal bakes are not tiled.
  job.eikonal = true;
  job.tile = Tile{1, 2};
  EXPECT_THROW(bake(job), BakeError);
}

}  // namespace hfx::vdb
