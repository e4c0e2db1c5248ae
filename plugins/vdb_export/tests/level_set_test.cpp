// The geometry phase: a valid narrow-band level set with the right volume and sign.
#include <gtest/gtest.h>
#include <openvdb/tools/Diagnostics.h>
#include <openvdb/tools/LevelSetMeasure.h>

#include <cmath>
#include <numbers>

#include "hfx/compile.h"
#include "hfx/program.h"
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

// A finer grid: many whole interior leaves (the vectorised path), the same checks.
TEST(LevelSet, FinerSphereIsValidWithTheRightVolume) {
  auto tape = tape_of(kSphere);
  LevelSetStats stats;
  openvdb::FloatGrid::Ptr grid = bake_level_set(tape, BoxRequest::cube(-1.2, 1.2, 257), 3.0f, &stats);
  EXPECT_GT(stats.band_leaves, 1000);
  openvdb::tools::CheckLevelSet<openvdb::FloatGrid> check(*grid);
  EXPECT_EQ(check.check(), "") << bad_gradients(*grid);
  EXPECT_NEAR(openvdb::tools::levelSetVolume(*grid) / (4.0 / 3.0 * std::numbers::pi), 1.0, 0.01);
  for (auto it = grid->cbeginValueAll(); it; ++it) ASSERT_TRUE(std::isfinite(*it));
}

// Voxels where the discrete gradient (Godunov, first order, as CheckLevelSet's) is outside
// [0.5, 1.5]: at sharp CSG edges even an exact distance field has such voxels (at a box's
// corner one-sided differences give sqrt 3), so CSG models are held to a share of them.
double bad_gradient_share(const openvdb::FloatGrid& grid) {
  auto acc = grid.getConstAccessor();
  const double h = grid.voxelSize()[0];
  long bad = 0, all = 0;
  for (auto it = grid.cbeginValueOn(); it; ++it, ++all) {
    double g = std::sqrt(openvdb::math::ISGradientNormSqrd<openvdb::math::FIRST_BIAS>::result(acc, it.getCoord())) / h;
    bad += g < 0.5 || g > 1.5;
  }
  return all ? double(bad) / all : 1.0;
}

// Smooth models that are not distances (scaled, blobby): valid bands, gradient test included.
TEST(LevelSet, SmoothNonDistanceModelsGiveValidBands) {
  const char* models[] = {
      "my_model(x[3], a[1]) { my_model = 100 * (1 - (x[1]^2 + 4 * x[2]^2 + x[3]^2)); }",
      "my_model(x[3], a[1]) { my_model = exp(-4*((x[1]-0.3)^2 + x[2]^2 + x[3]^2)) + exp(-4*((x[1]+0.3)^2 + x[2]^2 + x[3]^2)) - 0.6; }",
  };
  for (const char* text : models) {
    auto tape = tape_of(text);
    BoxRequest box = BoxRequest::cube(-1.3, 1.3, 105);
    openvdb::FloatGrid::Ptr grid = bake_level_set(tape, box);
    ASSERT_GT(grid->activeVoxelCount(), 1000u) << text;
    openvdb::tools::CheckLevelSet<openvdb::FloatGrid> check(*grid);
    std::string problems = check.check();
    EXPECT_EQ(problems, "") << text << "\n" << problems << bad_gradients(*grid);
  }
}

// CSG: every check but the gradient's, and few voxels off in that one (the distances are
// first order: near CSG edges they are the distance to the nearer face's surface, 7.6 % of
// the gear's band voxels fail the gradient test); the sign agrees with F.
void expect_valid_csg_band(const std::shared_ptr<const Tape>& tape, const BoxRequest& box,
                           Redistance redistance = Redistance::FirstOrder, double max_bad_share = 0.10) {
  openvdb::FloatGrid::Ptr grid = bake_level_set(tape, box, 3.0f, nullptr, {}, redistance);
  ASSERT_GT(grid->activeVoxelCount(), 1000u);
  openvdb::tools::CheckLevelSet<openvdb::FloatGrid> check(*grid);
  std::string problems = check.check(8);
  EXPECT_EQ(problems, "") << problems;
  EXPECT_LT(bad_gradient_share(*grid), max_bad_share) << bad_gradients(*grid);
  int checked = 0;
  for (auto it = grid->cbeginValueOn(); it; ++it) {
    openvdb::Vec3d p = grid->transform().indexToWorld(it.getCoord());
    test::Point ref = test::eval_at(*tape, {p.x(), p.y(), p.z()});
    if (!ref.ok || std::fabs(ref.f) < 1e-3) continue;
    ASSERT_EQ(*it < 0, ref.f > 0) << "at " << p << " F = " << ref.f << " level set " << *it;
    if (++checked == 20000) break;
  }
  EXPECT_GT(checked, 1000);
}

TEST(LevelSet, CsgBlockMinusBallIsAValidBand) {
  expect_valid_csg_band(tape_of("my_model(x[3], a[1]) { b = min(min(0.8 - abs(x[1]), 0.6 - abs(x[2])), 0.5 - abs(x[3]));"
                                " my_model = min(b, (x[1]-0.8)^2 + (x[2]-0.6)^2 + x[3]^2 - 0.25); }"),
                        BoxRequest::cube(-1.3, 1.3, 105));
}

TEST(LevelSet, CorpusGearIsAValidBand) {
  std::vector<Diagnostic> diags;
  auto program = Program::parse_file(std::string(HFX_SHARED_DIR) + "/corpus/models/bench_c1_gear.hf", diags);
  if (!program) GTEST_SKIP() << "../shared/corpus is absent";
  auto tape = compile(*program, program->default_object(), {}, diags);
  ASSERT_TRUE(tape);
  expect_valid_csg_band(tape, BoxRequest::cube(-1.5, 1.5, 129));
  // Fast sweeping: distances exact at the edges, so far fewer voxels off.
  expect_valid_csg_band(tape, BoxRequest::cube(-1.5, 1.5, 129), Redistance::Eikonal, 0.03);
}

TEST(LevelSet, EikonalSphereIsAValidBandWithTheRightVolume) {
  auto tape = tape_of(kSphere);
  openvdb::FloatGrid::Ptr grid = bake_level_set(tape, BoxRequest::cube(-1.25, 1.25, 101), 3.0f, nullptr, {},
                                                Redistance::Eikonal);
  openvdb::tools::CheckLevelSet<openvdb::FloatGrid> check(*grid);
  EXPECT_EQ(check.check(), "") << bad_gradients(*grid);
  EXPECT_NEAR(openvdb::tools::levelSetVolume(*grid) / (4.0 / 3.0 * std::numbers::pi), 1.0, 0.01);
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
