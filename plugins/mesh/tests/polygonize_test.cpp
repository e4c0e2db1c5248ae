// hfx/mesh/polygonize.h: closed, consistently oriented surfaces with the right Euler characteristic
// (sphere 2, torus 0, a two-hole block -2), vertices near the surface, the enclosed volume.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "hfx/mesh/polygonize.h"
#include "test_util.h"

using namespace hfx;

namespace {

struct Topology {
  bool closed = true;  // every edge in exactly two faces, once in each direction
  long euler = 0;      // V - E + F over the vertices that faces use
  long bad_edges = 0;
};

Topology topology(const mesh::Mesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  std::set<uint32_t> used;
  const long faces = long(m.face_count());
  for (size_t f = 0; f < m.face_count(); ++f) {
    auto face = m.face(f);
    for (size_t i = 0; i < face.size(); ++i) {
      uint32_t a = face[i], b = face[(i + 1) % face.size()];
      ++directed[{a, b}];
      used.insert(a);
    }
  }
  Topology t;
  long edges = 0;
  for (const auto& [e, n] : directed) {
    auto back = directed.find({e.second, e.first});
    int reverse = back == directed.end() ? 0 : back->second;
    if (n != 1 || reverse != 1) {
      t.closed = false;
      ++t.bad_edges;
    }
    if (e.first < e.second || reverse == 0) ++edges;
  }
  t.euler = long(used.size()) - edges + faces;
  return t;
}

// A fan of triangles per face (the faces are triangles and planar-ish quads).
double signed_volume(const mesh::Mesh& m) {
  auto tri = [&](uint32_t a, uint32_t b, uint32_t c) {
    const auto &p = m.points[a], &q = m.points[b], &r = m.points[c];
    return (double(p[0]) * (double(q[1]) * r[2] - double(q[2]) * r[1]) -
            double(p[1]) * (double(q[0]) * r[2] - double(q[2]) * r[0]) +
            double(p[2]) * (double(q[0]) * r[1] - double(q[1]) * r[0])) /
           6.0;
  };
  double v = 0;
  for (size_t f = 0; f < m.face_count(); ++f) {
    auto face = m.face(f);
    for (size_t i = 1; i + 1 < face.size(); ++i) v += tri(face[0], face[i], face[i + 1]);
  }
  return v;
}

std::shared_ptr<const Tape> tape_of(const std::string& text) {
  auto c = test::compile_text(text);
  EXPECT_TRUE(c.tape) << c.messages;
  return c.tape;
}

}  // namespace

TEST(Polygonize, SphereIsClosedWithEulerTwoAndVerticesOnTheSurface) {
  auto tape = tape_of("my_model(x[3], a[1]) { my_model = 0.8^2 - x[1]^2 - x[2]^2 - x[3]^2; }");
  ASSERT_TRUE(tape);
  BoxRequest box = BoxRequest::cube(-1, 1, 65);  // h = 1/32
  mesh::PolygonizeStats stats;
  mesh::Mesh m = mesh::polygonize(tape, box, {}, &stats);
  ASSERT_GT(m.points.size(), 1000u);
  Topology t = topology(m);
  EXPECT_TRUE(t.closed) << t.bad_edges << " edges not shared by exactly two faces";
  EXPECT_EQ(t.euler, 2);
  // Counter-clockwise from outside: a positive enclosed volume, within 1 % of the ball's.
  double ball = 4.0 / 3.0 * M_PI * 0.8 * 0.8 * 0.8;
  EXPECT_NEAR(signed_volume(m), ball, 0.01 * ball);
  // Near the surface: volumeToMesh puts a vertex in each voxel the surface crosses, from the
  // linear interpolation of F (not a distance) along its edges: within a voxel of it (hfx mesh
  // then moves them onto F = 0: tests/cli/cli_mesh.sh).
  double worst = 0;
  for (const auto& p : m.points) worst = std::max(worst, std::fabs(std::hypot(p[0], p[1], p[2]) - 0.8));
  EXPECT_LT(worst, box.h);
  EXPECT_GT(stats.active_voxels, 0);
  EXPECT_EQ(stats.sample.errors, 0);
  EXPECT_GT(stats.sample.culled, 0);  // the sampler's interval culling was at work
}

TEST(Polygonize, TorusIsClosedWithEulerZero) {
  auto tape = tape_of(R"(
my_model(x[3], a[1]) {
  r = sqrt(x[1]^2 + x[2]^2) - 0.6;
  my_model = 0.25^2 - r^2 - x[3]^2;
})");
  ASSERT_TRUE(tape);
  BoxRequest box = BoxRequest::cube(-1, 1, 81);
  mesh::Mesh m = mesh::polygonize(tape, box);
  Topology t = topology(m);
  EXPECT_TRUE(t.closed) << t.bad_edges << " bad edges";
  EXPECT_EQ(t.euler, 0);
  double torus = 2 * M_PI * M_PI * 0.6 * 0.25 * 0.25;
  EXPECT_NEAR(signed_volume(m), torus, 0.02 * torus);
  double worst = 0;
  for (const auto& p : m.points)
    worst = std::max(worst, std::fabs(std::hypot(std::hypot(p[0], p[1]) - 0.6, double(p[2])) - 0.25));
  EXPECT_LT(worst, box.h);
}

// A block with two drill holes has genus 2: Euler characteristic -2; with adaptivity the mesh
// has fewer polygons and is still closed.
TEST(Polygonize, GenusTwoBlockAndAdaptivity) {
  auto tape = tape_of(R"(
my_model(x[3], a[1]) {
  array corner[3];
  corner = [-0.8, -0.5, -0.3];
  block = hfBlock(x, corner, 1.6, 1.0, 0.6);
  h1 = 0.2^2 - (x[1] + 0.4)^2 - x[2]^2;
  h2 = 0.2^2 - (x[1] - 0.4)^2 - x[2]^2;
  my_model = block \ (h1 | h2);
})");
  ASSERT_TRUE(tape);
  BoxRequest box = BoxRequest::cube(-1, 1, 81);
  mesh::Mesh fine = mesh::polygonize(tape, box);
  Topology t = topology(fine);
  EXPECT_TRUE(t.closed) << t.bad_edges << " bad edges";
  EXPECT_EQ(t.euler, -2);
  mesh::PolygonizeOptions coarse;
  coarse.adaptivity = 0.5;
  mesh::Mesh adaptive = mesh::polygonize(tape, box, coarse);
  EXPECT_LT(adaptive.face_count(), fine.face_count() / 2);
  EXPECT_GT(signed_volume(adaptive), 0);
}

TEST(Polygonize, EmptyBoxAndThreads) {
  auto tape = tape_of("my_model(x[3], a[1]) { my_model = 0.3^2 - (x[1] - 5)^2 - x[2]^2 - x[3]^2; }");
  ASSERT_TRUE(tape);
  BoxRequest box = BoxRequest::cube(-1, 1, 33);
  EXPECT_TRUE(mesh::polygonize(tape, box).points.empty());
  box = BoxRequest::cube(4, 6, 33);
  box.threads = 1;
  mesh::Mesh one = mesh::polygonize(tape, box);
  box.threads = 2;
  mesh::Mesh two = mesh::polygonize(tape, box);
  EXPECT_EQ(one.points.size(), two.points.size());
  EXPECT_NEAR(signed_volume(one), signed_volume(two), 1e-9);
  EXPECT_TRUE(topology(two).closed);
}

// The HyperFun sample (superellipsoid, torus, soft object): at this resolution the surface
// passes between a culled full block and a culled empty one along the superellipsoid's side;
// the mesh must still be closed (it had 160 open edges there before the culled blocks'
// boundary layers were made active).
TEST(Polygonize, CorpusSampleIsClosedWhereCulledBlocksMeet) {
  std::string path = std::string(HFX_SHARED_DIR) + "/corpus/models/doc_sample_superell_torus_soft.hf";
  std::vector<Diagnostic> d;
  auto program = Program::parse_file(path, d);
  if (!program) GTEST_SKIP() << "no corpus at " << path;
  auto tape = compile(*program, 0, {}, d);
  ASSERT_TRUE(tape);
  const double h = 20.9274 / 256;  // hfx mesh --res 256 on the found bounds
  BoxRequest box;
  box.h = h;
  box.x0 = -5.34058 - 4 * h, box.y0 = -10.498 - 4 * h, box.z0 = -4.57764 - 4 * h;
  box.nx = 188, box.ny = 265, box.nz = 142;
  mesh::Mesh m = mesh::polygonize(tape, box);
  Topology t = topology(m);
  EXPECT_TRUE(t.closed) << t.bad_edges << " bad edges";
  EXPECT_GT(signed_volume(m), 300);  // all three parts (the torus alone is 69)
}
