// make_mesh.h: the request API writes the bytes `hfx mesh` / `hfx paint` write, hands back the
// same arrays without writing, paints an array of points as the scalar evaluator says,
// reports monotone progress up to 1, and a cancel from the progress callback at any stage
// throws Cancelled, leaves no file and keeps an old one.
#include "hfx/mesh/make_mesh.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <cmath>
#include <sstream>

#include "hfx/compile.h"
#include "hfx/program.h"
#include "test_util.h"

using namespace hfx;
using namespace hfx::mesh;
namespace fs = std::filesystem;

namespace {

const char* kBall = R"(
my_model(x[3], a[1], s[3])
{
  s[1] = 0.5 + 0.5*x[1]; s[2] = x[2]*x[2]; s[3] = 0.9 - 0.5*x[3];
  my_model = 0.64 - x[1]^2 - x[2]^2 - x[3]^2;
}
)";

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("hfx_make_mesh_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  size_t files() const { return size_t(std::distance(fs::directory_iterator(path), fs::directory_iterator())); }
};

std::shared_ptr<const Tape> compile_file(const std::string& path, std::shared_ptr<const Program>* program = nullptr) {
  std::vector<Diagnostic> d;
  auto p = Program::parse_file(path, d);
  EXPECT_TRUE(p) << path;
  if (!p) return nullptr;
  if (program) *program = p;
  return compile(*p, p->default_object(), {}, d);
}

MeshJob ball_job() {
  auto c = test::compile_text(kBall);
  EXPECT_TRUE(c.tape) << c.messages;
  MeshJob job;
  job.tape = c.tape;
  job.object = "my_model";
  job.res = 40;
  job.colors.map = parse_color_map({}, 3, "my_model");
  return job;
}

int run(const std::string& command) { return std::system((command + " 2>/dev/null").c_str()); }

}  // namespace

// The same request through the library and through `hfx mesh`: the same file, byte for byte.
TEST(MakeMesh, WritesTheBytesOfTheCommandLine) {
  TempDir dir;
  const std::string model = std::string(HFX_SOURCE_DIR) + "/examples/paper_fig8_textured_union.hf";
  std::shared_ptr<const Program> program;
  auto tape = compile_file(model, &program);
  ASSERT_TRUE(tape);
  for (std::string name : {"fig8.ply", "fig8.obj"}) {
    const fs::path cli = dir.path / ("cli_" + name), lib = dir.path / ("lib_" + name);
    ASSERT_EQ(run(std::string(HFX_CLI) + " mesh " + model + " --res 40 --threads 2 -o " + cli.string()), 0);
    MeshJob job;
    job.tape = tape;
    job.object = "my_model";
    job.res = 40;
    job.threads = 2;
    job.colors.map = parse_color_map({}, tape->s_dim, "my_model");
    job.colors.colorspace = program->declared_colorspace();
    job.output = lib.string();
    MeshOutput out = make_mesh(job);
    EXPECT_TRUE(out.region.automatic());
    EXPECT_GT(bytes_of(cli).size(), 10000u) << name;
    EXPECT_EQ(bytes_of(cli), bytes_of(lib)) << name;
  }
  // A given box, no projection, no colours, adaptivity.
  const std::string column = std::string(HFX_SOURCE_DIR) + "/examples/twisted_column.hf";
  auto column_tape = compile_file(column);
  ASSERT_TRUE(column_tape);
  const fs::path cli = dir.path / "cli_column.ply", lib = dir.path / "lib_column.ply";
  ASSERT_EQ(run(std::string(HFX_CLI) + " mesh " + column +
                " --res 50 --bbox -0.8,-0.8,-1.3,0.8,0.8,1.3 --no-project --adaptivity 0.2 -o " + cli.string()),
            0);
  MeshJob job;
  job.tape = column_tape;
  job.box = std::array<double, 6>{-0.8, -0.8, -1.3, 0.8, 0.8, 1.3};
  job.res = 50;
  job.project = false;
  job.polygonize.adaptivity = 0.2;
  job.output = lib.string();
  make_mesh(job);
  EXPECT_GT(bytes_of(cli).size(), 10000u);
  EXPECT_EQ(bytes_of(cli), bytes_of(lib));

  // hfx paint of that mesh with wood, and the library's paint of the same file.
  const std::string wood = std::string(HFX_SOURCE_DIR) + "/examples/wood_texture.hf";
  auto wood_tape = compile_file(wood);
  ASSERT_TRUE(wood_tape);
  const fs::path cli_wood = dir.path / "cli_wood.ply", lib_wood = dir.path / "lib_wood.ply";
  ASSERT_EQ(run(std::string(HFX_CLI) + " paint " + cli.string() + " " + wood + " -o " + cli_wood.string()), 0);
  PaintJob paint_job;
  paint_job.tape = wood_tape;
  paint_job.input = cli.string();
  paint_job.colors.map = parse_color_map({}, wood_tape->s_dim, "wood");
  paint_job.output = lib_wood.string();
  PaintOutput painted = paint(paint_job);
  EXPECT_EQ(painted.paint.errors, 0);
  EXPECT_GT(bytes_of(cli_wood).size(), 10000u);
  EXPECT_EQ(bytes_of(cli_wood), bytes_of(lib_wood));
}

// Without an output: no file, the same arrays as with one.
TEST(MakeMesh, ArraysWithoutWriting) {
  TempDir dir;
  MeshJob job = ball_job();
  MeshOutput arrays = make_mesh(job);
  EXPECT_EQ(dir.files(), 0u);
  ASSERT_GT(arrays.mesh.points.size(), 1000u);
  EXPECT_EQ(arrays.mesh.color_channels, 3);
  EXPECT_EQ(arrays.mesh.colors.size(), arrays.mesh.points.size() * 3);
  EXPECT_EQ(arrays.mesh.face_starts.size(), arrays.mesh.face_count() + 1);
  job.output = (dir.path / "ball.ply").string();
  MeshOutput written = make_mesh(job);
  EXPECT_EQ(written.mesh.points, arrays.mesh.points);
  EXPECT_EQ(written.mesh.face_vertices, arrays.mesh.face_vertices);
  EXPECT_EQ(written.mesh.face_starts, arrays.mesh.face_starts);
  EXPECT_EQ(written.mesh.colors, arrays.mesh.colors);
  Mesh back = read_mesh(job.output);
  EXPECT_EQ(back.points, arrays.mesh.points);
  EXPECT_EQ(back.face_vertices, arrays.mesh.face_vertices);
  // Vertices on the ball's surface after the projection.
  double worst = 0;
  for (const auto& p : arrays.mesh.points) worst = std::max(worst, std::fabs(std::hypot(p[0], p[1], p[2]) - 0.8));
  EXPECT_LT(worst, 1e-3 * arrays.region.h);
}

// An array of points (no faces): the colours are the scalar evaluator's attributes; a failing
// point is magenta, and the warning names it.
TEST(MakeMesh, PaintsAnArrayOfPointsAsTheScalarEvaluator) {
  auto c = test::compile_text(R"(
my_model(x[4], a[1], s[3])
{
  s[1] = 0.5 + 0.4*sin(3*x[1]); s[2] = x[2]*x[2] + 0.1*x[4]; s[3] = 0.5 / (x[3] - 0.25);
  my_model = 1 - x[1]^2 - x[2]^2 - x[3]^2;
})");
  ASSERT_TRUE(c.tape) << c.messages;
  PaintJob job;
  job.tape = c.tape;
  for (int i = 0; i < 700; ++i) {
    float t = float(i) / 700.0f;
    job.mesh.points.push_back({std::cos(17 * t), std::sin(11 * t) * 0.9f, t * 2 - 1});
  }
  job.mesh.points.push_back({0.1f, 0.2f, 0.25f});  // s[3] divides by zero
  job.at = {0, 0, 0, 0.5};
  job.colors.map = parse_color_map({}, 3, "my_model");
  job.colors.target_colorspace = "lin_rec709";
  std::vector<std::string> warnings;
  job.on_notice = [&](Notice kind, const std::string& text) {
    if (kind == Notice::Warning) warnings.push_back(text);
  };
  const size_t n = job.mesh.points.size();
  const auto points = job.mesh.points;
  PaintOutput out = paint(job);
  ASSERT_EQ(out.mesh.points.size(), n);
  ASSERT_EQ(out.mesh.color_channels, 3);
  EXPECT_EQ(out.paint.errors, 1);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("1 of 701 vertices had runtime errors (painted magenta)"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("test.hf:4:"), std::string::npos) << warnings[0];
  color::Converter conv = color::Config::load().converter("sRGB", "lin_rec709");
  for (size_t v = 0; v < n; ++v) {
    const auto& p = points[v];
    test::Point e = test::eval_at(*c.tape, {p[0], p[1], p[2], 0.5});
    const float* got = &out.mesh.colors[v * 3];
    if (!e.ok) {
      EXPECT_EQ(v, n - 1);
      EXPECT_EQ(got[0], 1.0f);
      EXPECT_EQ(got[1], 0.0f);
      EXPECT_EQ(got[2], 1.0f);
      continue;
    }
    double want[3] = {e.s[0], e.s[1], e.s[2]};
    conv.apply_one(want);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], 1e-5) << "point " << v;
  }
}

// Reports never go back, end at 1, and name the stages in order.
TEST(MakeMesh, ProgressIsMonotoneAndReachesOne) {
  TempDir dir;
  for (bool found : {true, false}) {
    MeshJob job = ball_job();
    if (!found) job.box = std::array<double, 6>{-1, -1, -1, 1, 1, 1};
    job.output = (dir.path / "ball.ply").string();
    std::vector<std::pair<double, std::string>> reports;
    job.progress.report = [&](double f, const char* stage) { reports.emplace_back(f, stage); };
    make_mesh(job);
    ASSERT_FALSE(reports.empty());
    for (size_t i = 1; i < reports.size(); ++i)
      EXPECT_LE(reports[i - 1].first, reports[i].first) << reports[i - 1].second << " then " << reports[i].second;
    EXPECT_EQ(reports.back().first, 1.0);
    EXPECT_EQ(reports.back().second, "writing");
    std::vector<std::string> stages;
    for (const auto& r : reports)
      if (stages.empty() || stages.back() != r.second) stages.push_back(r.second);
    std::vector<std::string> want = {"sampling", "polygonising", "projecting", "painting", "writing"};
    if (found) want.insert(want.begin(), "bounds");
    EXPECT_EQ(stages, want);
  }
  // paint: reading, painting, writing
  MeshJob job = ball_job();
  job.output = (dir.path / "ball.ply").string();
  make_mesh(job);
  PaintJob p;
  p.tape = job.tape;
  p.input = job.output;
  p.output = (dir.path / "painted.obj").string();
  p.colors.map = job.colors.map;
  std::vector<std::pair<double, std::string>> reports;
  p.progress.report = [&](double f, const char* stage) { reports.emplace_back(f, stage); };
  paint(p);
  ASSERT_FALSE(reports.empty());
  for (size_t i = 1; i < reports.size(); ++i) EXPECT_LE(reports[i - 1].first, reports[i].first);
  EXPECT_EQ(reports.front().second, "reading");
  EXPECT_EQ(reports.back(), std::make_pair(1.0, std::string("writing")));
}

// A cancel set by the progress callback in any stage: Cancelled, no new file, no temporary
// file, the old output as it was.
TEST(MakeMesh, CancelFromProgressLeavesTheOldFile) {
  TempDir dir;
  const fs::path out = dir.path / "ball.ply";
  {
    std::ofstream(out) << "old contents";
  }
  for (std::string stage : {"bounds", "sampling", "polygonising", "projecting", "painting", "writing"}) {
    MeshJob job = ball_job();
    job.output = out.string();
    std::atomic<bool> stop{false};
    bool seen = false;
    job.progress.cancel = &stop;
    job.progress.report = [&](double, const char* s) {
      if (s == stage) seen = true, stop = true;
    };
    EXPECT_THROW(make_mesh(job), Cancelled) << stage;
    EXPECT_TRUE(seen) << stage;
    EXPECT_EQ(bytes_of(out), "old contents") << stage;
    EXPECT_EQ(dir.files(), 1u) << stage;
  }
  // Without an old file: nothing appears.
  MeshJob job = ball_job();
  job.output = (dir.path / "new.obj").string();
  std::atomic<bool> stop{false};
  job.progress.cancel = &stop;
  job.progress.report = [&](double, const char* s) {
    if (std::string(s) == "writing") stop = true;
  };
  EXPECT_THROW(make_mesh(job), Cancelled);
  EXPECT_FALSE(fs::exists(job.output));
  EXPECT_EQ(dir.files(), 1u);
  // paint, cancelled while painting.
  for (std::string stage : {"painting", "writing"}) {
    PaintJob p;
    p.tape = job.tape;
    for (int i = 0; i < 5000; ++i) p.mesh.points.push_back({float(i) / 5000.0f, 0, 0});
    p.colors.map = job.colors.map;
    p.output = out.string();
    std::atomic<bool> flag{false};
    p.progress.cancel = &flag;
    p.progress.report = [&](double, const char* s) {
      if (s == stage) flag = true;
    };
    EXPECT_THROW(paint(p), Cancelled) << stage;
    EXPECT_EQ(bytes_of(out), "old contents");
    EXPECT_EQ(dir.files(), 1u);
  }
}

// Errors: no surface in the box (the message filled in), an unbounded object.
TEST(MakeMesh, Errors) {
  MeshJob job = ball_job();
  job.box = std::array<double, 6>{5, 5, 5, 6, 6, 6};
  try {
    make_mesh(job);
    ADD_FAILURE() << "no error";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("no surface of object 'my_model' in the box (41x41x41 points)"),
              std::string::npos)
        << e.what();
  }
  auto half = test::compile_text("my_model(x[3], a[1]) { my_model = -x[1]; }");
  ASSERT_TRUE(half.tape);
  MeshJob unbounded;
  unbounded.tape = half.tape;
  unbounded.object = "half";
  unbounded.messages.unbounded = "{object} has no end";
  try {
    make_mesh(unbounded);
    ADD_FAILURE() << "no error";
  } catch (const RegionError& e) {
    EXPECT_EQ(e.kind, RegionError::Unbounded);
    EXPECT_EQ(std::string(e.what()), "half has no end");
  }
  MeshJob none;
  EXPECT_THROW(make_mesh(none), std::invalid_argument);
}

// A model that computes its colour only inside (the paper's Fig. 8 does: `if (model > 0)`):
// the vertices of its surface, on F = 0 either side by rounding, take the colour of the
// point half a voxel inside; painted at the vertices themselves about half would be black.
TEST(MakeMesh, SurfaceColoursAreTheInsides) {
  auto c = test::compile_text(R"(
my_model(x[3], a[1], s[3])
{
  f = 0.64 - x[1]^2 - x[2]^2 - x[3]^2 + 0.1*sin(5*x[1]);
  s[1] = 0; s[2] = 0; s[3] = 0;
  if (f > 0) then
    s[1] = 1; s[2] = 0.5 + 0.3*x[2]; s[3] = 0.1;
  endif;
  my_model = f;
}
)");
  ASSERT_TRUE(c.tape) << c.messages;
  MeshJob job;
  job.tape = c.tape;
  job.object = "my_model";
  job.res = 48;
  job.colors.map = parse_color_map({}, 3, "my_model");
  MeshOutput out = make_mesh(job);
  const Mesh& m = out.mesh;
  ASSERT_GT(m.points.size(), 1000u);
  ASSERT_EQ(m.color_channels, 3);
  size_t black = 0;
  for (size_t v = 0; v < m.points.size(); ++v) {
    black += m.colors[3 * v] == 0.0f;
    // The inside's colour, not just any: s[2] follows y half a voxel in.
    EXPECT_NEAR(m.colors[3 * v + 1], 0.5 + 0.3 * m.points[v][1], 0.3 * out.region.h + 1e-3) << v;
  }
  EXPECT_EQ(black, 0u);

  // The same vertices painted where they are: the specks the inset removes.
  Mesh at_vertices = m;
  PaintRequest req;
  req.map = job.colors.map;
  req.at.assign(3, 0.0);
  paint_vertices(c.tape, at_vertices, req);
  size_t black_at_vertices = 0;
  for (size_t v = 0; v < m.points.size(); ++v) black_at_vertices += at_vertices.colors[3 * v] == 0.0f;
  EXPECT_GT(black_at_vertices, m.points.size() / 10);
}
