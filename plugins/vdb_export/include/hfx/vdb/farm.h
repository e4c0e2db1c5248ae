// Farm bakes on Slurm, planned as plain data (no Slurm, no OpenVDB here, testable without
// either): which (frame, tile) items a bake has, which of them are still to do (--resume),
// how they are grouped into the tasks of a job array (K items per task), the files each item
// and each merge writes, and the text of the two sbatch scripts (the bake array and the
// dependent merge array). `hfx farm slurm` (cli/cmd_farm.cpp) submits and watches them; see
// docs/farm.md.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace hfx::vdb::farm {

struct SlurmRequest {
  std::string hfx;                       // the hfx binary the tasks run (an absolute path)
  std::string model;                     // the model (absolute)
  std::vector<std::string> vdb_options;  // the hfx vdb options every task gets (not -o, --frames,
                                         // --time, --tile, --threads, --quiet)
  std::string output;                    // the final file's name (absolute), as hfx vdb -o
  int tiles = 1;                         // N (1: no tiles, no merge)
  std::optional<int> first_frame, last_frame;  // --frames F0:F1 (none: one file)
  double t0 = 0, t1 = 1;                 // --time T0:T1
  int per_task = 1;                      // K items per array task
  std::string workdir;                   // scripts, logs and tile parts (absolute)
  std::string chdir;                     // the tasks' working directory
  std::string partition, account;        // "" : the site's default
  int cpus_per_task = 1;
  int merge_cpus_per_task = 0;           // the merge tasks' (0: cpus_per_task)
  std::string job_name = "hfx";
};

// One unit of work: frame `frame` (0 without frames) at time `time`, tile `tile` of the
// request's tiles (1-based; 0 without tiles); `path` is the file its hfx vdb writes.
struct Item {
  int frame = 0;
  double time = 0;
  int tile = 0;
  std::string path;
};

// The merge of one frame's tiles into its final file.
struct Merge {
  int frame = 0;
  std::vector<std::string> parts;
  std::string output;
};

struct SlurmPlan {
  std::vector<Item> items;                // the items to bake, frame-major, tile-minor
  std::vector<std::vector<int>> tasks;    // array task k bakes items[tasks[k][...]]
  std::vector<Merge> merges;              // merge task k (tiles > 1 only)
  std::string bake_script, merge_script;  // the sbatch scripts ("" when nothing to do)
  std::string bake_script_path, merge_script_path, log_dir;
  // The log of array task `task` of job `job` (the scripts' --output pattern).
  std::string bake_log(const std::string& job, int task) const;
  std::string merge_log(const std::string& job, int task) const;
};

// The whole bake's items and merges; with `exists` (--resume), only what is missing: an item
// whose file is missing and whose frame's final file is missing, a merge whose final file is
// missing. Throws std::invalid_argument for a bad request (tiles, per_task, frames).
SlurmPlan plan_slurm(const SlurmRequest& request, const std::function<bool(const std::string&)>& exists = {});

// x[4] of frame f in F0..F1 with time T0..T1, exactly as hfx vdb computes it.
double frame_time(int f, int first, int last, double t0, double t1);

// One word for a POSIX shell: single-quoted unless it is plain.
std::string shell_quote(const std::string& word);

// Slurm job states: final ones (a task ended) and the one that means success.
bool is_final_state(const std::string& state);
inline bool is_completed(const std::string& state) { return state == "COMPLETED"; }

// A line of `squeue -h -r -t all -o '%i|%T|%N'` or `sacct -n -P -X -o JobID,State,NodeList`:
// "123_4|FAILED|node7" -> job "123", task 4, state "FAILED", node "node7". A state such as
// "CANCELLED by 0" keeps its first word. False for lines of other jobs' steps or ranges
// ("123_[5-9]", "123.batch").
struct TaskState {
  std::string job;
  int task = -1;
  std::string state, node;
};
bool parse_task_state(const std::string& line, TaskState& out);

}  // namespace hfx::vdb::farm
