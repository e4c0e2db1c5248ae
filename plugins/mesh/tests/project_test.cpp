// project.h: vertices near a surface end on it; steps are bounded; failing points stay.
#include "hfx/mesh/project.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

using namespace hfx;

TEST(Project, PointsNearASphereLandOnIt) {
  // Not a distance: F = R^2 - |x|^2 (gradient 2|x|), as most FRep models.
  auto c = test::compile_text("my_model(x[3], a[1]) { my_model = 0.64 - x[1]^2 - x[2]^2 - x[3]^2; }");
  ASSERT_TRUE(c.tape) << c.messages;
  std::vector<std::array<float, 3>> points;
  for (int i = 0; i < 500; ++i) {
    double t = i * 0.37, u = i * 0.11;
    double r = 0.8 + 0.02 * std::sin(i * 1.3);  // up to 0.02 off
    points.push_back(
        {float(r * std::cos(t) * std::sin(u)), float(r * std::sin(t) * std::sin(u)), float(r * std::cos(u))});
  }
  mesh::ProjectRequest req;
  req.max_step = 0.025;
  req.at = {0, 0, 0};
  mesh::ProjectResult r = mesh::project_to_surface(c.tape, points, req);
  EXPECT_GT(r.moved, 400);
  EXPECT_LT(r.max_abs_f_after, r.max_abs_f_before);
  for (const auto& p : points) EXPECT_NEAR(std::hypot(p[0], p[1], p[2]), 0.8, 1e-6);
}

TEST(Project, MovesAreBoundedAndErrorsStay) {
  // F fails for x[1] < 0 (sqrt of a negative number); the surface is the plane x[3] = 0.
  auto c = test::compile_text("my_model(x[3], a[1]) { my_model = sqrt(x[1]) * 0 - x[3]; }");
  ASSERT_TRUE(c.tape) << c.messages;
  std::vector<std::array<float, 3>> points = {{0.5f, 0, 0.3f}, {-0.5f, 0, 0.01f}, {0.5f, 0, 0.01f}};
  mesh::ProjectRequest req;
  req.max_step = 0.05;  // total at most 0.1: the first point cannot reach the plane
  req.at = {0, 0, 0};
  mesh::project_to_surface(c.tape, points, req);
  EXPECT_NEAR(points[0][2], 0.3f - 0.1f, 1e-6);
  EXPECT_EQ(points[1][2], 0.01f);  // runtime error: unchanged
  EXPECT_NEAR(points[2][2], 0.0f, 1e-7);
  EXPECT_EQ(points[0][0], 0.5f);
}
