// write_vdb_file compresses leaf buffers on several threads: the file must be byte for byte
// what OpenVDB's own io::File writes for the same grids (but the random UUID in the header).
#include <gtest/gtest.h>
#include <openvdb/io/File.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include <tbb/task_arena.h>
#include <unistd.h>

#include "vdb_file.h"

namespace hfx::vdb {
namespace {

namespace fs = std::filesystem;

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Magic, file version, library version, "has grid offsets": then the 36-character UUID.
constexpr size_t kUuidAt = 8 + 4 + 8 + 1, kUuidSize = 36;

TEST(VdbFile, LeafBuffersWrittenInParallelGiveOpenVdbsBytes) {
  openvdb::initialize();
  const fs::path dir = fs::temp_directory_path() / ("hfx_vdb_file_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // A level set of some thousand leaves (many runs of leaves, the last one short), a colour
  // grid on its topology, a fog volume saved as half floats, an empty grid.
  auto surface = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(1.0f, openvdb::Vec3f(0.1f), 0.02f, 3.0f);
  surface->setName("surface");
  auto colour = openvdb::Vec3SGrid::create(openvdb::Vec3s(0));
  colour->setTree(std::make_shared<openvdb::Vec3STree>(surface->tree(), openvdb::Vec3s(0), openvdb::TopologyCopy()));
  for (auto it = colour->tree().beginValueOn(); it; ++it) {
    const openvdb::Coord c = it.getCoord();
    it.setValue(openvdb::Vec3s(c.x() * 0.01f, c.y() * 0.02f, float(c.z() % 7)));
  }
  colour->setName("color");
  colour->setTransform(surface->transformPtr());
  auto fog = openvdb::FloatGrid::create(0.0f);
  fog->setTree(std::make_shared<openvdb::FloatTree>(surface->tree(), 0.0f, openvdb::TopologyCopy()));
  for (auto it = fog->tree().beginValueOn(); it; ++it) it.setValue(0.001f * float(it.getCoord().x() & 255));
  fog->setName("density");
  fog->setSaveFloatAsHalf(true);
  auto empty = openvdb::FloatGrid::create(2.0f);
  empty->setName("empty");
  ASSERT_GT(surface->tree().leafCount(), 1000u);
  const openvdb::GridCPtrVec grids{surface, colour, fog, empty};
  openvdb::MetaMap meta;
  meta.insertMeta("hfx_model", openvdb::StringMetadata("ball.hf"));

  const fs::path ours = dir / "ours.vdb", theirs = dir / "theirs.vdb";
  tbb::task_arena(2).execute([&] { write_vdb_file(ours.string(), grids, meta, Progress{}, /*space_check=*/false); });
  {
    openvdb::io::File file(theirs.string());
    file.write(grids, meta);
    file.close();
  }
  const std::string a = bytes_of(ours), b = bytes_of(theirs);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), kUuidAt + kUuidSize);
  EXPECT_TRUE(a.compare(0, kUuidAt, b, 0, kUuidAt) == 0);
  EXPECT_TRUE(a.compare(kUuidAt + kUuidSize, std::string::npos, b, kUuidAt + kUuidSize, std::string::npos) == 0)
      << "the files differ past the header";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hfx::vdb
