// Farm bakes on Slurm as plain data: the items, the tasks and the scripts (hfx/vdb/farm.h).
#include "hfx/vdb/farm.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "hfx/vdb/job.h"

namespace hfx::vdb::farm {

namespace {

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string join_words(const std::vector<std::string>& words) {
  std::string s;
  for (const std::string& w : words) s += (s.empty() ? "" : " ") + shell_quote(w);
  return s;
}

// The #SBATCH lines both scripts share.
void header(std::ostringstream& s, const SlurmRequest& r, const std::string& name, size_t tasks,
            const std::string& log, int cpus) {
  s << "#!/bin/bash\n";
  s << "#SBATCH --job-name=" << shell_quote(name) << "\n";
  s << "#SBATCH --array=0-" << tasks - 1 << "\n";
  s << "#SBATCH --output=" << shell_quote(log) << "\n";
  s << "#SBATCH --cpus-per-task=" << cpus << "\n";
  if (!r.chdir.empty()) s << "#SBATCH --chdir=" << shell_quote(r.chdir) << "\n";
  if (!r.partition.empty()) s << "#SBATCH --partition=" << shell_quote(r.partition) << "\n";
  if (!r.account.empty()) s << "#SBATCH --account=" << shell_quote(r.account) << "\n";
  s << "set -u\n";
  // Each step runs under `step`: what it runs and where goes to the log, and its failure
  // ends the task with its exit code (the task is then FAILED).
  s << "step() {\n"
       "  echo \"hfx farm: task ${SLURM_ARRAY_JOB_ID:-?}_${SLURM_ARRAY_TASK_ID:-?} on $(hostname): $*\" >&2\n"
       "  \"$@\" || { rc=$?; echo \"hfx farm: failed (exit $rc): $*\" >&2; exit $rc; }\n"
       "}\n";
}

}  // namespace

std::string shell_quote(const std::string& w) {
  bool plain = !w.empty();
  for (char c : w)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || std::string_view("_-+./:,=@%").find(c) != std::string_view::npos))
      plain = false;
  if (plain) return w;
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

double frame_time(int f, int first, int last, double t0, double t1) {
  double u = last > first ? double(f - first) / (last - first) : 0.0;
  return t0 + u * (t1 - t0);
}

std::string SlurmPlan::bake_log(const std::string& job, int task) const {
  return log_dir + "/bake_" + job + "_" + std::to_string(task) + ".log";
}
std::string SlurmPlan::merge_log(const std::string& job, int task) const {
  return log_dir + "/merge_" + job + "_" + std::to_string(task) + ".log";
}

SlurmPlan plan_slurm(const SlurmRequest& r, const std::function<bool(const std::string&)>& exists) {
  if (r.tiles < 1 || r.tiles > kMaxTiles)
    throw std::invalid_argument("--tiles: " + std::to_string(r.tiles) + " must be in 1.." + std::to_string(kMaxTiles));
  if (r.per_task < 1) throw std::invalid_argument("--per-task: " + std::to_string(r.per_task) + " must be at least 1");
  if (r.merge_cpus_per_task < 0) throw std::invalid_argument("--merge-cpus must be at least 1");
  if (r.cpus_per_task < 1) throw std::invalid_argument("--cpus-per-task must be at least 1");
  if (r.first_frame.has_value() != r.last_frame.has_value() ||
      (r.first_frame && (*r.first_frame < 0 || *r.last_frame < *r.first_frame)))
    throw std::invalid_argument("--frames: must be whole frame numbers F0:F1 with 0 <= F0 <= F1");
  if (r.workdir.empty() || r.output.empty() || r.hfx.empty() || r.model.empty())
    throw std::invalid_argument("farm: the request needs hfx, model, output and workdir");
  namespace fs = std::filesystem;
  SlurmPlan plan;
  plan.log_dir = r.workdir + "/logs";
  plan.bake_script_path = r.workdir + "/bake.sh";
  plan.merge_script_path = r.workdir + "/merge.sh";
  // Tiles go to the work folder, so that the final files appear only through the merge.
  const std::string parts_base = r.workdir + "/parts/" + fs::path(r.output).filename().string();
  const bool tiled = r.tiles > 1;
  const std::string task_output = tiled ? parts_base : r.output;

  std::vector<int> frames;
  if (r.first_frame)
    for (int f = *r.first_frame; f <= *r.last_frame; ++f) frames.push_back(f);
  else
    frames.push_back(0);
  auto final_of = [&](int f) { return r.first_frame ? frame_path(r.output, f) : r.output; };
  for (int f : frames) {
    const std::string final_path = final_of(f);
    if (exists && exists(final_path)) continue;  // this frame is done
    const double t = r.first_frame ? frame_time(f, *r.first_frame, *r.last_frame, r.t0, r.t1) : 0.0;
    Merge m{f, {}, final_path};
    for (int i = 1; i <= r.tiles; ++i) {
      const std::string frame_file = r.first_frame ? frame_path(task_output, f) : task_output;
      Item it{f, t, tiled ? i : 0, tiled ? tile_path(frame_file, i, r.tiles) : frame_file};
      if (tiled) m.parts.push_back(it.path);
      if (!(exists && tiled && exists(it.path))) plan.items.push_back(it);
    }
    if (tiled) plan.merges.push_back(m);
  }
  for (size_t k = 0; k < plan.items.size(); k += r.per_task) {
    plan.tasks.emplace_back();
    for (size_t j = k; j < std::min(plan.items.size(), k + r.per_task); ++j) plan.tasks.back().push_back(int(j));
  }

  if (!plan.tasks.empty()) {
    std::ostringstream s;
    header(s, r, r.job_name + "-bake", plan.tasks.size(), plan.log_dir + "/bake_%A_%a.log", r.cpus_per_task);
    s << "threads=${SLURM_CPUS_PER_TASK:-1}\n";
    s << "case \"${SLURM_ARRAY_TASK_ID:?}\" in\n";
    for (size_t k = 0; k < plan.tasks.size(); ++k) {
      s << "  " << k << ")\n";
      for (int j : plan.tasks[k]) {
        const Item& it = plan.items[j];
        std::vector<std::string> w = {r.hfx, "vdb", r.model, "-o", task_output};
        w.insert(w.end(), r.vdb_options.begin(), r.vdb_options.end());
        if (r.first_frame) {
          const std::string f = std::to_string(it.frame), t = number(it.time);
          w.insert(w.end(), {"--frames", f + ":" + f, "--time", t + ":" + t});
        }
        if (tiled) w.insert(w.end(), {"--tile", std::to_string(it.tile) + "/" + std::to_string(r.tiles)});
        s << "    step " << join_words(w) << " --threads \"$threads\" --quiet\n";
      }
      s << "    ;;\n";
    }
    s << "  *) echo \"hfx farm: no task $SLURM_ARRAY_TASK_ID in this array\" >&2; exit 2 ;;\nesac\n";
    plan.bake_script = s.str();
  }
  if (!plan.merges.empty()) {
    std::ostringstream s;
    header(s, r, r.job_name + "-merge", plan.merges.size(), plan.log_dir + "/merge_%A_%a.log",
           r.merge_cpus_per_task > 0 ? r.merge_cpus_per_task : r.cpus_per_task);
    s << "case \"${SLURM_ARRAY_TASK_ID:?}\" in\n";
    for (size_t k = 0; k < plan.merges.size(); ++k) {
      const Merge& m = plan.merges[k];
      std::vector<std::string> w = {r.hfx, "vdb-merge"};
      w.insert(w.end(), m.parts.begin(), m.parts.end());
      w.insert(w.end(), {"-o", m.output, "--quiet"});
      s << "  " << k << ")\n    step " << join_words(w) << "\n";
      // The merged file is written: its tiles are not needed any more.
      s << "    rm -f " << join_words(m.parts) << "\n    ;;\n";
    }
    s << "  *) echo \"hfx farm: no task $SLURM_ARRAY_TASK_ID in this array\" >&2; exit 2 ;;\nesac\n";
    plan.merge_script = s.str();
  }
  return plan;
}

bool is_final_state(const std::string& s) {
  for (const char* f : {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY", "PREEMPTED",
                        "BOOT_FAIL", "DEADLINE", "REVOKED", "SPECIAL_EXIT"})
    if (s == f) return true;
  return false;
}

bool parse_task_state(const std::string& line, TaskState& out) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string part;
  while (std::getline(ss, part, '|')) f.push_back(part);
  if (f.size() < 2) return false;
  const std::string& id = f[0];
  size_t us = id.find('_');
  if (us == std::string::npos || us == 0 || id.find_first_of(".[") != std::string::npos) return false;
  const std::string task = id.substr(us + 1);
  if (task.empty() || task.find_first_not_of("0123456789") != std::string::npos) return false;
  out.job = id.substr(0, us);
  out.task = std::stoi(task);
  std::string state = f[1];
  while (!state.empty() && (state.back() == ' ' || state.back() == '+')) state.pop_back();
  out.state = state.substr(0, state.find(' '));
  out.node = f.size() > 2 ? f[2] : "";
  while (!out.node.empty() && (out.node.back() == ' ' || out.node.back() == '\n')) out.node.pop_back();
  return true;
}

}  // namespace hfx::vdb::farm
