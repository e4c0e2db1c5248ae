// Farm plans (hfx/vdb/farm.h), without Slurm: items frame-major, K per task, tile parts in the
// work folder, merges per frame, --resume keeps only what is missing, the scripts' commands,
// squeue/sacct lines.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "hfx/vdb/farm.h"

namespace hfx::vdb::farm {
namespace {

SlurmRequest request() {
  SlurmRequest r;
  r.hfx = "/opt/hfx/bin/hfx";
  r.model = "/m/ball.hf";
  r.vdb_options = {"--res", "40", "--bbox", "-1,-1,-1,1,1,1"};
  r.output = "/out/ball.vdb";
  r.workdir = "/w";
  return r;
}

TEST(Farm, FramesAndTilesIntoTasks) {
  SlurmRequest r = request();
  r.tiles = 2;
  r.first_frame = 1;
  r.last_frame = 12;
  r.per_task = 4;
  SlurmPlan p = plan_slurm(r);
  ASSERT_EQ(p.items.size(), 24u);
  ASSERT_EQ(p.tasks.size(), 6u);
  EXPECT_EQ(p.items[0].frame, 1);
  EXPECT_EQ(p.items[0].tile, 1);
  EXPECT_EQ(p.items[1].tile, 2);
  EXPECT_EQ(p.items[0].path, "/w/parts/ball.0001.tile1of2.vdb");
  EXPECT_EQ(p.items[23].path, "/w/parts/ball.0012.tile2of2.vdb");
  EXPECT_DOUBLE_EQ(p.items[23].time, 1.0);
  ASSERT_EQ(p.merges.size(), 12u);
  EXPECT_EQ(p.merges[6].output, "/out/ball.0007.vdb");
  EXPECT_EQ(p.merges[6].parts.size(), 2u);
  EXPECT_NE(p.bake_script.find("#SBATCH --array=0-5"), std::string::npos);
  EXPECT_NE(p.bake_script.find("--frames 7:7 --time 0.54545454545454541:0.54545454545454541 --tile 1/2"),
            std::string::npos)
      << p.bake_script;
  EXPECT_NE(p.bake_script.find("--threads \"$threads\""), std::string::npos);
  EXPECT_NE(p.bake_script.find("threads=${SLURM_CPUS_PER_TASK:-1}"), std::string::npos);
  EXPECT_NE(p.merge_script.find("#SBATCH --array=0-11"), std::string::npos);
  EXPECT_NE(p.merge_script.find("vdb-merge /w/parts/ball.0012.tile1of2.vdb /w/parts/ball.0012.tile2of2.vdb -o "
                                "/out/ball.0012.vdb"),
            std::string::npos);
  EXPECT_EQ(p.bake_log("42", 3), "/w/logs/bake_42_3.log");
  r.cpus_per_task = 8;
  r.merge_cpus_per_task = 2;
  p = plan_slurm(r);
  EXPECT_NE(p.bake_script.find("#SBATCH --cpus-per-task=8\n"), std::string::npos);
  EXPECT_NE(p.merge_script.find("#SBATCH --cpus-per-task=2\n"), std::string::npos);
}

TEST(Farm, NoTilesNoMerge) {
  SlurmRequest r = request();
  r.first_frame = 1;
  r.last_frame = 12;
  r.per_task = 4;
  SlurmPlan p = plan_slurm(r);
  EXPECT_EQ(p.tasks.size(), 3u);
  EXPECT_TRUE(p.merges.empty());
  EXPECT_TRUE(p.merge_script.empty());
  EXPECT_EQ(p.items[4].path, "/out/ball.0005.vdb");
  EXPECT_EQ(p.bake_script.find("--tile"), std::string::npos);
}

TEST(Farm, ResumeKeepsWhatIsMissing) {
  SlurmRequest r = request();
  r.tiles = 3;
  r.first_frame = 1;
  r.last_frame = 3;
  std::set<std::string> have = {"/out/ball.0001.vdb", "/w/parts/ball.0002.tile2of3.vdb"};
  SlurmPlan p = plan_slurm(r, [&](const std::string& f) { return have.count(f) > 0; });
  ASSERT_EQ(p.items.size(), 5u);  // frame 2: tiles 1 and 3; frame 3: all
  EXPECT_EQ(p.items[0].path, "/w/parts/ball.0002.tile1of3.vdb");
  EXPECT_EQ(p.items[1].path, "/w/parts/ball.0002.tile3of3.vdb");
  ASSERT_EQ(p.merges.size(), 2u);
  EXPECT_EQ(p.merges[0].frame, 2);
  EXPECT_EQ(p.merges[0].parts.size(), 3u);
  have = {"/out/ball.0001.vdb", "/w/parts/ball.0002.tile1of3.vdb", "/w/parts/ball.0002.tile2of3.vdb",
          "/w/parts/ball.0002.tile3of3.vdb", "/out/ball.0003.vdb"};
  p = plan_slurm(r, [&](const std::string& f) { return have.count(f) > 0; });
  EXPECT_TRUE(p.items.empty());
  EXPECT_TRUE(p.bake_script.empty());
  ASSERT_EQ(p.merges.size(), 1u);  // frame 2's tiles are all there, not merged yet
}

TEST(Farm, RefusesBadRequests) {
  SlurmRequest r = request();
  r.per_task = 0;
  EXPECT_THROW(plan_slurm(r), std::invalid_argument);
  r = request();
  r.tiles = 0;
  EXPECT_THROW(plan_slurm(r), std::invalid_argument);
}

TEST(Farm, ShellQuoteAndStates) {
  EXPECT_EQ(shell_quote("/a/b.vdb"), "/a/b.vdb");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote(""), "''");
  TaskState t;
  ASSERT_TRUE(parse_task_state("123_4|FAILED|node7", t));
  EXPECT_EQ(t.job, "123");
  EXPECT_EQ(t.task, 4);
  EXPECT_EQ(t.state, "FAILED");
  EXPECT_EQ(t.node, "node7");
  ASSERT_TRUE(parse_task_state("9_0|CANCELLED by 0|", t));
  EXPECT_EQ(t.state, "CANCELLED");
  EXPECT_FALSE(parse_task_state("123_[5-9]|PENDING|", t));
  EXPECT_FALSE(parse_task_state("123_4.batch|COMPLETED|n", t));
  EXPECT_TRUE(is_final_state("TIMEOUT"));
  EXPECT_FALSE(is_final_state("RUNNING"));
}

}  // namespace
}  // namespace hfx::vdb::farm
