// The geometry phase: a valid narrow-band level set with the right volume and sign.
#include <gtest/gtest.h>
#include <openvdb/tools/Diagnostics.h>
#include <openvdb/tools/LevelSetMeasure.h>

#include <cmath>
#include <numbers>

#include "level_set.h"
#include "test_util.h"

namespace hfx::vdb {
namespace {

std::shared_ptr<const Tape> tape_of(const std::string& text) {
  test::Compiled c = test::compile_text(text);
  EXPECT_TRUE(c.tape) << c.messages;
  return c.tape;
}

// Where CheckLevelSet's gradient check fails: a few voxels, for the failure message.
std::string bad_gradients(const openvdb::FloatGrid& grid) {
  std::string out;
  auto acc = grid.getConstAccessor();
  const double h = grid.voxelSize()[0];
  int shown = 0;
  for (auto it = grid.cbeginValueOn(); it && shown < 8; ++it) {
    openvdb::Coord c = it.getCoord();
    double g = std::sqrt(openvdb::math::ISGradientNormSqrd<openvdb::math::FIRST_BIAS>::result(acc, c)) / h;
    if (g < 0.5 || g > 1.5) {
      openvdb::Vec3d w = grid.transform().indexToWorld(c);
      out += "  |grad| " + std::to_string(g) + " at " + std::to_string(w.x()) + "," + std::to_string(w.y()) + "," +
             std::to_string(w.z()) + " value " + std::to_string(*it) + " neighbours";
      for (int a = 0; a < 3; ++a)
        for (int sgn : {-1, 1}) {
          openvdb::Coord n = c;
          n[a] += sgn;
          out += " " + std::to_string(acc.getValue(n));
        }
      out += "\n";
      ++shown;
    }
  }
  return out;
}

const char* kSphere = "my_model(x[3], a[1]) { my_model = 1 - (x[1]^2 + x[2]^2 + x[3]^2); }";

TEST(LevelSet, SphereIsAValidNarrowBandWithTheRightVolume) {
  auto tape = tape_of(kSphere);
  BoxRequest box = BoxRequest::cube(-1.25, 1.25, 101);  // h = 0.025: 40 voxels per radius
  LevelSetStats stats;
  openvdb::FloatGrid::Ptr grid = bake_level_set(tape, box, 3.0f, &stats);
  ASSERT_TRUE(grid);
  EXPECT_EQ(grid->getGridClass(), openvdb::GRID_LEVEL_SET);
  EXPECT_NEAR(grid->background(), 3 * 0.025, 1e-6);
  EXPECT_NEAR(grid->voxelSize()[0], 0.025, 1e-12);
  EXPECT_GT(stats.active_voxels, 1000);
  EXPECT_EQ(stats.active_voxels, long(grid->activeVoxelCount()));

  openvdb::tools::CheckLevelSet<openvdb::FloatGrid> check(*grid);
  std::string problems = check.check();
  EXPECT_EQ(problems, "") << problems << bad_gradients(*grid);

  const double volume = openvdb::tools::levelSetVolume(*grid);
  const double exact = 4.0 / 3.0 * std::numbers::pi;
  EXPECT_NEAR(volume / exact, 1.0, 0.01);

  // Negative inside, positive outside, about the distance near the surface.
  auto acc = grid->getConstAccessor();
  auto value_at = [&](double x, double y, double z) {
    openvdb::Coord ijk = grid->transform().worldToIndexNodeCentered(openvdb::Vec3d(x, y, z));
    return acc.getValue(ijk);
  };
  EXPECT_LT(value_at(0, 0, 0), 0.0f);
  EXPECT_GT(value_at(1.2, 0, 0), 0.0f);
  EXPECT_NEAR(value_at(0.95, 0, 0), -0.05f, 0.01);
  EXPECT_NEAR(value_at(0, 1.05, 0), 0.05f, 0.01);
  // Index (0,0,0) is the box's corner.
  openvdb::Vec3d corner = grid->transform().indexToWorld(openvdb::Coord(0, 0, 0));
  EXPECT_NEAR(corner.x(), -1.25, 1e-12);
  EXPECT_NEAR(corner.z(), -1.25, 1e-12);
}

TEST(LevelSet, EmptyBoxGivesAnEmptyGrid) {
  auto tape = tape_of(kSphere);
  BoxRequest box = BoxRequest::cube(5, 6, 33);
  openvdb::FloatGrid::Ptr grid = bake_level_set(tape, box);
  EXPECT_EQ(grid->activeVoxelCount(), 0u);
  EXPECT_GT(grid->getConstAccessor().getValue(openvdb::Coord(3, 3, 3)), 0.0f);
}

TEST(LevelSet, RuntimeErrorPointsCountAsOutsideAndNoNaNIsWritten) {
  // sqrt of a negative number fails for x[1] < -0.5: that half is outside.
  auto tape = tape_of("my_model(x[3], a[1]) { my_model = sqrt(x[1] + 0.5) * 0 + 1 - (x[1]^2 + x[2]^2 + x[3]^2); }");
  BoxRequest box = BoxRequest::cube(-1.25, 1.25, 65);
  LevelSetStats stats;
  openvdb::FloatGrid::Ptr grid = bake_level_set(tape, box, 3.0f, &stats);
  EXPECT_GT(stats.sample.stats.errors, 0);
  EXPECT_FALSE(stats.sample.first_error.empty());
  for (auto it = grid->cbeginValueAll(); it; ++it) ASSERT_TRUE(std::isfinite(*it));
  auto acc = grid->getConstAccessor();
  auto ijk = grid->transform().worldToIndexNodeCentered(openvdb::Vec3d(-0.8, 0, 0));
  EXPECT_GT(acc.getValue(ijk), 0.0f);
  ijk = grid->transform().worldToIndexNodeCentered(openvdb::Vec3d(0.3, 0, 0));
  EXPECT_LT(acc.getValue(ijk), 0.0f);
}

TEST(LevelSet, BadBoxIsRejected) {
  auto tape = tape_of(kSphere);
  BoxRequest box = BoxRequest::cube(0, 0, 1);
  EXPECT_THROW(bake_level_set(tape, box), std::invalid_argument);
}

}  // namespace
}  // namespace hfx::vdb
