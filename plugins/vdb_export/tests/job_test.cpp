// Whole bake requests (hfx/vdb/job.h): a job equals the bake hfx vdb made before the move
// (same grids, values and metadata), frame sequences name their files, progress is
// monotone and reaches 1, and a cancel (from the progress callback) throws hfx::Cancelled,
// writes nothing and keeps the old file.
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>
#include <openvdb/io/File.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <unistd.h>

#include "hfx/compile.h"
#include "hfx/program.h"
#include "hfx/region.h"
#include "hfx/vdb/job.h"

namespace hfx::vdb {
namespace {

namespace fs = std::filesystem;

const char* kBall = R"(
my_model(x[3], a[1], s[4]) {
  s[1] = 0.5 + 0.4 * x[1];
  s[2] = 0.25;
  s[3] = 0.5 + 0.4 * x[3];
  s[4] = 0.5 + 0.5 * x[2];
  my_model = a[1] - (x[1]^2 + x[2]^2 + x[3]^2);
}
)";

// A ball growing with time x[4].
const char* kGrowing = R"(
my_model(x[4], a[1]) {
  r = 0.5 + 0.5 * x[4];
  my_model = r * r - (x[1]^2 + x[2]^2 + x[3]^2);
}
)";

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("hfx_job_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
  std::set<std::string> files() const {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(path)) out.insert(e.path().filename().string());
    return out;
  }
};

std::shared_ptr<const Program> parse(const char* text) {
  std::vector<Diagnostic> diags;
  auto p = Program::parse("ball.hf", text, diags);
  EXPECT_TRUE(p && !has_errors(diags));
  return p;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

struct File {
  openvdb::GridPtrVecPtr grids;
  openvdb::MetaMap::Ptr meta;
};
File read_all(const std::string& path) {
  openvdb::initialize();
  openvdb::io::File file(path);
  file.open();
  File f{file.getGrids(), file.getMetadata()};
  file.close();
  return f;
}

std::map<std::string, std::string> strings(const openvdb::MetaMap& m) {
  std::map<std::string, std::string> out;
  for (auto it = m.beginMeta(); it != m.endMeta(); ++it) out[it->first] = it->second->str();
  return out;
}

template <class GridT>
void expect_same_values(const openvdb::GridBase& a, const openvdb::GridBase& b) {
  const auto& ga = static_cast<const GridT&>(a);
  const auto& gb = static_cast<const GridT&>(b);
  ASSERT_TRUE(ga.tree().hasSameTopology(gb.tree())) << a.getName();
  auto acc = gb.getConstAccessor();
  long n = 0;
  for (auto it = ga.cbeginValueOn(); it; ++it, ++n) ASSERT_EQ(*it, acc.getValue(it.getCoord())) << a.getName();
  EXPECT_GT(n, 0) << a.getName();
}

// The bake as cli/cmd_vdb.cpp's run_vdb made it before the move (found bounds, band + 1
// padding, the metadata), for `hfx vdb ball.hf --res 40 --a 1`.
TEST(BakeJob, EqualsTheCommandLinesBake) {
  TempDir dir;
  auto program = parse(kBall);
  CompileOptions options;
  options.a = {1};
  std::vector<Diagnostic> diags;
  auto tape = compile(*program, 0, options, diags);
  ASSERT_TRUE(tape);
  RegionRequest rr;
  rr.frames = {{0, 0, 0}};
  rr.frame_labels = {""};
  rr.flat_margin = 0.5;
  rr.res = 40;
  rr.grid_pad_cells = 4;
  rr.max_points_per_axis = kMaxPointsPerAxis;
  rr.object = "my_model";
  Region region = resolve_region(tape, rr);
  BakeRequest req;
  req.box = region.box();
  req.box.at = {0, 0, 0};
  req.maps = {{"color", {0, 1, 2}}};
  char geometry[256];
  std::snprintf(geometry, sizeof geometry, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", region.lo[0], region.lo[1], region.lo[2],
                region.hi[0], region.hi[1], region.hi[2]);
  char h[32];
  std::snprintf(h, sizeof h, "%.17g", region.h);
  req.metadata = {{"hfx_model", "ball.hf"},       {"hfx_object", "my_model"}, {"hfx_a", "1"},
                  {"hfx_units", "model units"},   {"hfx_bbox", geometry},     {"hfx_voxel_size", h},
                  {"hfx_colorspace", "lin_rec709"}, {"hfx_colorspace_authored", "sRGB"}};
  req.metadata.push_back({"hfx_bake_id", bake_id(program->source().text(), req)});
  bake_vdb(tape, req, dir / "old.vdb");

  BakeJob job;
  job.program = program;
  job.model_path = "ball.hf";
  job.a = std::vector<double>{1};
  job.res = 40;
  job.output = dir / "new.vdb";
  std::vector<std::string> bounds;
  job.on_bounds = [&](const std::string& line) { bounds.push_back(line); };
  BakeJobResult r = bake(job);
  ASSERT_EQ(r.frames.size(), 1u);
  EXPECT_EQ(r.frames[0].path, dir / "new.vdb");
  EXPECT_EQ(bounds.size(), 1u);

  File a = read_all(dir / "old.vdb"), b = read_all(dir / "new.vdb");
  EXPECT_EQ(strings(*a.meta), strings(*b.meta));
  EXPECT_EQ(strings(*b.meta).at("hfx_colorspace"), "lin_rec709");
  ASSERT_EQ(a.grids->size(), 3u);
  ASSERT_EQ(a.grids->size(), b.grids->size());
  for (size_t i = 0; i < a.grids->size(); ++i) {
    const openvdb::GridBase& ga = *(*a.grids)[i];
    const openvdb::GridBase& gb = *(*b.grids)[i];
    EXPECT_EQ(ga.getName(), gb.getName());
    EXPECT_EQ(strings(ga), strings(gb)) << ga.getName();
    EXPECT_EQ(ga.transform(), gb.transform());
    if (ga.isType<openvdb::FloatGrid>()) expect_same_values<openvdb::FloatGrid>(ga, gb);
    else expect_same_values<openvdb::Vec3SGrid>(ga, gb);
  }
}

TEST(BakeJob, FromAPathWithGridsAndMaps) {
  TempDir dir;
  { std::ofstream(dir / "ball.hf") << kBall; }
  BakeJob job;
  job.model_path = dir / "ball.hf";
  job.a = std::vector<double>{1};
  job.box = std::array<double, 6>{-1, -1, -1, 1, 1, 1};
  job.voxel_size = 0.1;
  job.maps = {{"Cd", {0, 1, 2}}, {"opacity", {3}}};
  job.color_name = "Cd";
  job.grids = std::vector<std::string>{"surface", "opacity", "Cd"};
  job.units = "m";
  job.output = dir / "ball.vdb";
  bake(job);
  File f = read_all(job.output);
  std::set<std::string> names;
  for (auto& g : *f.grids) names.insert(g->getName());
  EXPECT_EQ(names, (std::set<std::string>{"surface", "opacity", "Cd"}));
  EXPECT_EQ(strings(*f.meta).at("hfx_units"), "m");
  EXPECT_EQ(strings(*f.meta).at("hfx_bbox"), "-1,-1,-1,1,1,1");
}

TEST(BakeJob, RequestErrorsSayWhatIsWrong) {
  TempDir dir;
  BakeJob job;
  job.program = parse(kBall);
  job.model_path = "ball.hf";
  job.output = dir / "x.vdb";
  job.res = 20;
  job.a = std::vector<double>{1, 2};
  try {
    bake(job);
    FAIL();
  } catch (const BakeError& e) {
    EXPECT_EQ(e.kind, BakeError::BadRequest);
    EXPECT_NE(std::string(e.what()).find("takes 1 value"), std::string::npos) << e.what();
  }
  job.a.reset();
  job.object = "nope";
  EXPECT_THROW(bake(job), BakeError);
  EXPECT_TRUE(dir.files().empty());
}

TEST(BakeJob, FrameSequenceNamesFiles) {
  TempDir dir;
  BakeJob job;
  job.program = parse(kGrowing);
  job.res = 16;
  job.frames = FrameRange{3, 5, 0.0, 1.0};
  job.output = dir / "grow.vdb";
  std::vector<std::pair<size_t, int>> started;
  job.on_frame_start = [&](size_t index, size_t count, int frame, const std::string&) {
    EXPECT_EQ(count, 3u);
    started.push_back({index, frame});
  };
  BakeJobResult r = bake(job);
  EXPECT_EQ(dir.files(), (std::set<std::string>{"grow.0003.vdb", "grow.0004.vdb", "grow.0005.vdb"}));
  ASSERT_EQ(r.frames.size(), 3u);
  EXPECT_EQ(started, (std::vector<std::pair<size_t, int>>{{0, 3}, {1, 4}, {2, 5}}));
  EXPECT_DOUBLE_EQ(r.frames[1].time, 0.5);
  // One grid for every frame: the bounds of the largest (r = 1 at the last frame).
  for (const FrameResult& f : r.frames) EXPECT_EQ(f.box.nx, r.frames[0].box.nx);
  auto meta = strings(*read_all(dir / "grow.0004.vdb").meta);
  EXPECT_EQ(meta.at("hfx_frame"), "4");
  EXPECT_EQ(meta.at("hfx_time"), "0.5");

  job.on_frame_start = nullptr;
  job.output = dir / "g_##.vdb";
  job.frames = FrameRange{7, 7, 0.25, 0.25};
  bake(job);
  EXPECT_TRUE(fs::exists(dir / "g_07.vdb"));
  EXPECT_EQ(frame_path("out/a.vdb", 12), "out/a.0012.vdb");
  EXPECT_EQ(frame_path("a_###", 5), "a_005");
}

TEST(BakeJob, ProgressIsMonotoneAndReachesOne) {
  TempDir dir;
  BakeJob job;
  job.program = parse(kGrowing);
  job.res = 32;
  job.frames = FrameRange{1, 2, 0.0, 1.0};
  job.output = dir / "p.vdb";
  std::vector<double> fractions;
  std::set<std::string> stages;
  job.progress.report = [&](double f, const char* stage) {
    fractions.push_back(f);
    stages.insert(stage);
  };
  bake(job);
  ASSERT_FALSE(fractions.empty());
  for (size_t i = 1; i < fractions.size(); ++i) EXPECT_LE(fractions[i - 1], fractions[i]) << i;
  EXPECT_GE(fractions.front(), 0.0);
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
  EXPECT_EQ(stages, (std::set<std::string>{"bounds", "sampling", "writing"}));
}

// Cancelling from the progress callback at each stage: Cancelled, no file, no temporary,
// the old file as it was.
TEST(BakeJob, CancelLeavesNoFileAndKeepsTheOldOne) {
  for (const char* when : {"bounds", "sampling", "attributes", "writing"}) {
    TempDir dir;
    { std::ofstream(dir / "ball.vdb") << "old"; }
    std::atomic<bool> stop{false};
    BakeJob job;
    job.program = parse(kBall);
    job.a = std::vector<double>{1};
    job.res = 48;
    job.output = dir / "ball.vdb";
    job.progress.cancel = &stop;
    job.progress.report = [&](double, const char* stage) {
      if (std::string(stage) == when) stop = true;
    };
    EXPECT_THROW(bake(job), Cancelled) << when;
    EXPECT_EQ(dir.files(), std::set<std::string>{"ball.vdb"}) << when;
    EXPECT_EQ(read_bytes(dir / "ball.vdb"), "old") << when;
  }
}

TEST(BakeJob, CancelInASequenceKeepsTheFramesDone) {
  TempDir dir;
  std::atomic<bool> stop{false};
  BakeJob job;
  job.program = parse(kGrowing);
  job.res = 16;
  job.frames = FrameRange{1, 4, 0.0, 1.0};
  job.output = dir / "s.vdb";
  job.progress.cancel = &stop;
  job.on_frame = [&](const FrameResult& f, const BakeJobResult&) {
    if (f.frame == 2) stop = true;
  };
  EXPECT_THROW(bake(job), Cancelled);
  EXPECT_EQ(dir.files(), (std::set<std::string>{"s.0001.vdb", "s.0002.vdb"}));
}

}  // namespace
}  // namespace hfx::vdb
