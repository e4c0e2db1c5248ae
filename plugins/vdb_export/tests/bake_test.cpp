// Whole bakes read back with OpenVDB: grids, classes, metadata, colours equal to the
// evaluator's after colour conversion, attributes extended off the surface, atomic writes.
#include <gtest/gtest.h>
#include <openvdb/io/File.h>
#include <openvdb/tools/Diagnostics.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "hfx/color.h"
#include "hfx/vdb/bake.h"
#include "test_util.h"

namespace hfx::vdb {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<const Tape> tape_of(const std::string& text) {
  test::Compiled c = test::compile_text(text);
  EXPECT_TRUE(c.tape) << c.messages;
  return c.tape;
}

// A ball whose colour varies with position everywhere (s[4]: a float attribute).
const char* kColouredBall = R"(
my_model(x[3], a[1], s[4]) {
  s[1] = 0.5 + 0.4 * x[1];
  s[2] = 0.25;
  s[3] = 0.5 + 0.4 * x[3];
  s[4] = 0.5 + 0.5 * x[2];
  my_model = 1 - (x[1]^2 + x[2]^2 + x[3]^2);
}
)";

// Red only inside, as many models do it: the band outside must still be red.
const char* kRedInside = R"(
my_model(x[3], a[1], s[3]) {
  f = 1 - (x[1]^2 + x[2]^2 + x[3]^2);
  if (f > 0) then s[1] = 1; s[2] = 0; s[3] = 0; endif;
  my_model = f;
}
)";

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("hfx_vdb_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

BakeRequest ball_request() {
  BakeRequest req;
  req.box = BoxRequest::cube(-1.3, 1.3, 53);  // h = 0.05
  req.maps = {{"color", {0, 1, 2}}, {"opacity", {3}}};
  req.metadata = {{"hfx_model", "ball.hf"}, {"hfx_object", "my_model"}};
  return req;
}

openvdb::GridPtrVecPtr read_all(const std::string& path, openvdb::MetaMap::Ptr* meta = nullptr) {
  openvdb::initialize();
  openvdb::io::File file(path);
  file.open();
  auto grids = file.getGrids();
  if (meta) *meta = file.getMetadata();
  file.close();
  return grids;
}

template <class GridT>
typename GridT::Ptr find_grid(const openvdb::GridPtrVecPtr& grids, const std::string& name) {
  for (auto& g : *grids)
    if (g->getName() == name) return openvdb::gridPtrCast<GridT>(g);
  return nullptr;
}

TEST(Bake, WritesTheGridsWithClassesAndMetadata) {
  TempDir dir;
  const std::string path = (dir.path / "ball.vdb").string();
  BakeStats st = bake_vdb(tape_of(kColouredBall), ball_request(), path);
  ASSERT_TRUE(fs::exists(path));
  ASSERT_EQ(st.grids.size(), 4u);
  openvdb::MetaMap::Ptr meta;
  auto grids = read_all(path, &meta);
  ASSERT_EQ(grids->size(), 4u);
  auto surface = find_grid<openvdb::FloatGrid>(grids, "surface");
  auto density = find_grid<openvdb::FloatGrid>(grids, "density");
  auto color = find_grid<openvdb::Vec3SGrid>(grids, "color");
  auto opacity = find_grid<openvdb::FloatGrid>(grids, "opacity");
  ASSERT_TRUE(surface && density && color && opacity);
  EXPECT_EQ(surface->getGridClass(), openvdb::GRID_LEVEL_SET);
  EXPECT_EQ(density->getGridClass(), openvdb::GRID_FOG_VOLUME);
  EXPECT_EQ(color->getVectorType(), openvdb::VEC_INVARIANT);
  EXPECT_EQ(surface->metaValue<std::string>("hfx_model"), "ball.hf");
  EXPECT_EQ(color->metaValue<std::string>("hfx_colorspace"), "lin_rec709");
  EXPECT_FALSE(meta->metaValue<std::string>("hfx_version").empty());
  EXPECT_EQ(meta->metaValue<std::string>("hfx_object"), "my_model");
  openvdb::tools::CheckLevelSet<openvdb::FloatGrid> check(*surface);
  EXPECT_EQ(check.check(), "");
  // Density: 1 deep inside, 0 outside, within [0, 1].
  auto dacc = density->getConstAccessor();
  auto index = [&](double x, double y, double z) {
    return surface->transform().worldToIndexNodeCentered(openvdb::Vec3d(x, y, z));
  };
  EXPECT_FLOAT_EQ(dacc.getValue(index(0, 0, 0)), 1.0f);
  EXPECT_FLOAT_EQ(dacc.getValue(index(1.25, 0, 0)), 0.0f);
  for (auto it = density->cbeginValueOn(); it; ++it) ASSERT_TRUE(*it >= 0 && *it <= 1) << *it;
  // The attribute grids live on the band.
  EXPECT_EQ(color->activeVoxelCount(), surface->activeVoxelCount());
  EXPECT_EQ(st.attribute_errors, 0);
  EXPECT_EQ(long(surface->activeVoxelCount()), st.surface_voxels);
}

TEST(Bake, ColoursEqualTheEvaluatorsAfterConversion) {
  for (const char* target : {"lin_rec709", "ACEScg"}) {
    TempDir dir;
    const std::string path = (dir.path / "ball.vdb").string();
    auto tape = tape_of(kColouredBall);
    BakeRequest req = ball_request();
    req.color_to = target;
    bake_vdb(tape, req, path);
    auto grids = read_all(path);
    auto surface = find_grid<openvdb::FloatGrid>(grids, "surface");
    auto color = find_grid<openvdb::Vec3SGrid>(grids, "color");
    auto opacity = find_grid<openvdb::FloatGrid>(grids, "opacity");
    ASSERT_TRUE(surface && color && opacity);
    hfx::color::Converter conv = hfx::color::Config::load().converter("sRGB", target);
    EXPECT_FALSE(conv.is_noop());
    auto sacc = surface->getConstAccessor();
    auto oacc = opacity->getConstAccessor();
    const double h = surface->voxelSize()[0];
    int compared = 0;
    for (auto it = color->cbeginValueOn(); it; ++it) {
      // Voxels well inside carry the attributes at their own point.
      if (!(sacc.getValue(it.getCoord()) < -h)) continue;
      openvdb::Vec3d p = color->transform().indexToWorld(it.getCoord());
      test::Point ref = test::eval_at(*tape, {p.x(), p.y(), p.z()});
      ASSERT_TRUE(ref.ok);
      double rgb[3] = {ref.s[0], ref.s[1], ref.s[2]};
      conv.apply_one(rgb);
      openvdb::Vec3s v = *it;
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(v[c], rgb[c], 2e-5) << target << " at " << p;
      ASSERT_NEAR(oacc.getValue(it.getCoord()), ref.s[3], 1e-6);
      ++compared;
    }
    EXPECT_GT(compared, 500) << target;
  }
}

TEST(Bake, AttributesAreExtendedOffTheSurface) {
  TempDir dir;
  const std::string path = (dir.path / "red.vdb").string();
  BakeRequest req = ball_request();
  req.maps = {{"Cd", {0, 1, 2}}};
  req.color_name = "Cd";
  req.color_to = "sRGB";  // keep the numbers as authored
  bake_vdb(tape_of(kRedInside), req, path);
  auto grids = read_all(path);
  auto surface = find_grid<openvdb::FloatGrid>(grids, "surface");
  auto color = find_grid<openvdb::Vec3SGrid>(grids, "Cd");
  ASSERT_TRUE(surface && color);
  auto sacc = surface->getConstAccessor();
  long outside = 0;
  for (auto it = color->cbeginValueOn(); it; ++it) {
    openvdb::Vec3s v = *it;
    ASSERT_NEAR(v[0], 1.0f, 1e-6) << "at " << color->transform().indexToWorld(it.getCoord()) << " distance "
                                  << sacc.getValue(it.getCoord());
    ASSERT_NEAR(v[1], 0.0f, 1e-6);
    outside += sacc.getValue(it.getCoord()) > 0;
  }
  EXPECT_GT(outside, 1000);
}

TEST(Bake, HalfFloatFilesAreSmallerAndReadBack) {
  TempDir dir;
  auto tape = tape_of(kColouredBall);
  BakeRequest req = ball_request();
  bake_vdb(tape, req, (dir.path / "full.vdb").string());
  req.half = true;
  bake_vdb(tape, req, (dir.path / "half.vdb").string());
  EXPECT_LT(fs::file_size(dir.path / "half.vdb"), fs::file_size(dir.path / "full.vdb"));
  auto grids = read_all((dir.path / "half.vdb").string());
  auto surface = find_grid<openvdb::FloatGrid>(grids, "surface");
  ASSERT_TRUE(surface);
  EXPECT_LT(surface->getConstAccessor().getValue(openvdb::Coord(26, 26, 26)), 0.0f);
}

TEST(Bake, AFailedBakeLeavesTheOldFileIntact) {
  TempDir dir;
  const std::string path = (dir.path / "keep.vdb").string();
  {
    std::ofstream old(path);
    old << "old contents";
  }
  BakeRequest req = ball_request();
  req.box = BoxRequest::cube(5, 6, 17);  // misses the ball: no surface
  EXPECT_THROW(bake_vdb(tape_of(kColouredBall), req, path), BakeError);
  req = ball_request();
  req.maps = {{"color", {0, 1, 7}}};  // s[8] does not exist
  EXPECT_THROW(bake_vdb(tape_of(kColouredBall), req, path), BakeError);
  req = ball_request();
  req.color_to = "no_such_space";
  EXPECT_THROW(bake_vdb(tape_of(kColouredBall), req, path), BakeError);
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "old contents");
  // No temporary files are left behind.
  int files = 0;
  for ([[maybe_unused]] auto& e : fs::directory_iterator(dir.path)) ++files;
  EXPECT_EQ(files, 1);
}

TEST(Bake, AMissingFolderIsAClearError) {
  try {
    bake_vdb(tape_of(kColouredBall), ball_request(), "/nonexistent_hfx_dir/out.vdb");
    FAIL() << "no error";
  } catch (const BakeError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

TEST(Bake, AttributeRuntimeErrorsAreZeroNotNaN) {
  TempDir dir;
  const std::string path = (dir.path / "err.vdb").string();
  // s[1] fails (log of a negative number) on the x < 0 half.
  auto tape = tape_of(R"(
my_model(x[3], a[1], s[1]) {
  s[1] = log(x[1] + 0.001);
  my_model = 1 - (x[1]^2 + x[2]^2 + x[3]^2);
}
)");
  BakeRequest req = ball_request();
  req.maps = {{"heat", {0}}};
  BakeStats st = bake_vdb(tape, req, path);
  EXPECT_GT(st.attribute_errors, 0);
  auto grids = read_all(path);
  auto heat = find_grid<openvdb::FloatGrid>(grids, "heat");
  ASSERT_TRUE(heat);
  long zeros = 0;
  for (auto it = heat->cbeginValueAll(); it; ++it) {
    ASSERT_TRUE(std::isfinite(*it));
    zeros += it.isVoxelValue() && it.isValueOn() && *it == 0.0f;
  }
  EXPECT_GT(zeros, 0);
}

}  // namespace
}  // namespace hfx::vdb
