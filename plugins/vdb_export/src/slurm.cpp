// A farm bake on Slurm: check, plan, submit with sbatch, watch with squeue/sacct (hfx/vdb/slurm.h).
#include "hfx/vdb/slurm.h"

#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "hfx/atomic_file.h"

namespace hfx::vdb {

namespace {

namespace fs = std::filesystem;
using namespace farm;
using Clock = std::chrono::steady_clock;

BakeError bad(const std::string& m) { return BakeError(m, BakeError::BadRequest); }

// Runs a shell command line; its exit code and output (stdout and stderr).
std::pair<int, std::string> run_command(const std::string& line) {
  std::string out;
  FILE* p = popen((line + " 2>&1").c_str(), "r");
  if (!p) return {127, "cannot run: " + line};
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128, out};
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  return s;
}

// The last `n` lines of a file ("" when it cannot be read), indented.
std::string tail_of(const std::string& path, int n) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::string s;
  for (size_t i = lines.size() > size_t(n) ? lines.size() - n : 0; i < lines.size(); ++i) s += "\n    " + lines[i];
  return s;
}

std::string number17(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string numbers17(const std::vector<double>& values) {
  std::string s;
  for (double v : values) s += (s.empty() ? "" : ",") + number17(v);
  return s;
}

// What an array task bakes, for messages: "frames 5..8, tiles 1,2 of 2".
std::string task_text(const SlurmPlan& plan, const std::vector<int>& items, int tiles, bool frames) {
  const int f0 = plan.items[items.front()].frame, f1 = plan.items[items.back()].frame;
  std::string s;
  if (frames) s = f0 == f1 ? "frame " + std::to_string(f0) : "frames " + std::to_string(f0) + ".." + std::to_string(f1);
  if (tiles > 1) {
    std::set<int> t;
    for (int j : items) t.insert(plan.items[j].tile);
    std::string ts;
    for (int i : t) ts += (ts.empty() ? "" : ",") + std::to_string(i);
    s += (s.empty() ? "" : ", ") + std::string(t.size() > 1 ? "tiles " : "tile ") + ts + " of " + std::to_string(tiles);
  }
  return s;
}

// Checks the whole request as the tasks will see it (the model, its object and a[], the
// grids, maps and colour spaces, the box and grid over every frame, the tiles against the
// grid) and returns the region every task bakes.
Region check_bake(const SlurmBake& r) {
  BakeJob job = r.bake;
  job.tape.reset();
  job.program.reset();
  job.tile.reset();
  job.bounds_only = true;
  job.progress = Progress{nullptr, r.progress.cancel};
  job.on_diagnostic = nullptr;
  job.on_bounds = nullptr;
  const Region region = bake(job).region;
  if (r.tiles > 1) {
    const BoxRequest box = region.box();
    const int n[3] = {box.nx, box.ny, box.nz};
    tile_box(n, 1, r.tiles);  // a grid too small for the tiles: BakeError (BadRequest)
  }
  return region;
}

struct Watched {
  std::string state, node;
};

// The jobs submitted and their tasks' states, polled until every task ended.
class Watch {
 public:
  Watch(const SlurmBake& r, const SlurmPlan& plan, std::string bake_job, std::string merge_job)
      : r_(r), plan_(plan), bake_(std::move(bake_job)), merge_(std::move(merge_job)) {
    for (size_t k = 0; k < plan.tasks.size(); ++k) expected_.push_back({bake_, int(k)});
    for (size_t k = 0; k < plan.merges.size(); ++k) expected_.push_back({merge_, int(k)});
    ids_ = bake_ + (bake_.empty() || merge_.empty() ? "" : ",") + merge_;
  }

  // Polls until every task ended; throws BakeError (a task ended otherwise, the deadline)
  // or Cancelled (the jobs are then cancelled).
  void run() {
    const auto start = Clock::now();
    std::string last_status;
    while (true) {
      poll();
      size_t done = 0, bakes_done = 0, merges_done = 0, failed = 0;
      for (const auto& t : expected_) {
        const Watched& w = seen_[t];
        if (!is_final_state(w.state) && w.state != "UNKNOWN") continue;
        ++done;
        if (is_completed(w.state)) (t.first == bake_ ? bakes_done : merges_done)++;
        else if (!cancelled_merge(t, w)) ++failed;
      }
      // A failed bake task: the merges can never run (afterok); the other bake tasks finish.
      if (failed > 0 && !merge_.empty() && !merges_cancelled_) {
        run_command("scancel " + merge_);
        merges_cancelled_ = true;
        say("hfx farm: a bake task failed: cancelled the merge array " + merge_);
      }
      std::string status = "hfx farm: " + std::to_string(bakes_done) + "/" + std::to_string(plan_.tasks.size()) +
                           " bake tasks" +
                           (merge_.empty() ? "" : ", " + std::to_string(merges_done) + "/" +
                                                     std::to_string(plan_.merges.size()) + " merges") +
                           " completed" + (failed ? ", " + std::to_string(failed) + " ended otherwise" : "");
      if (status != last_status) say(status);
      last_status = status;
      r_.progress(double(done) / double(expected_.size()), "farm");
      if (done == expected_.size()) break;
      // Sleep in steps of 0.1 s, so that a cancel is seen at once.
      const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      const auto until = Clock::now() + std::chrono::milliseconds(elapsed < 30 ? 500 : 2000);
      while (Clock::now() < until) {
        if (r_.progress.cancelled()) {
          cancel_all();
          throw Cancelled();
        }
        if (std::chrono::duration<double>(Clock::now() - start).count() > r_.deadline_seconds) {
          cancel_all();
          throw BakeError("farm slurm: the deadline of " + number17(r_.deadline_seconds) +
                          " s passed; cancelled the jobs " + ids_ + "; not finished:" + unfinished() +
                          "\n(run again with resume (--resume) to submit what is missing)");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    }
    fail_unless_completed();
  }

  const std::string& ids() const { return ids_; }
  void cancel_all() const { run_command("scancel " + bake_ + " " + merge_); }

 private:
  using Task = std::pair<std::string, int>;

  void say(const std::string& line) const {
    if (r_.on_message) r_.on_message(line);
  }
  // The merges hfx cancelled itself (a bake task failed) are not failures of their own.
  bool cancelled_merge(const Task& t, const Watched& w) const {
    return t.first == merge_ && merges_cancelled_ && w.state == "CANCELLED";
  }

  void absorb(const std::string& text, std::set<Task>& reported) {
    std::istringstream lines(text);
    for (std::string l; std::getline(lines, l);) {
      TaskState ts;
      if (!parse_task_state(l, ts) || (ts.job != bake_ && ts.job != merge_)) continue;
      reported.insert({ts.job, ts.task});
      Watched& w = seen_[{ts.job, ts.task}];
      if (!is_final_state(w.state)) w = {ts.state, ts.node};
    }
  }

  // squeue (every state while the controller remembers the job), sacct for what it forgot
  // (where accounting is on); a task in neither for 10 polls in a row ended unseen.
  void poll() {
    std::set<Task> reported;
    absorb(run_command("squeue -h -r -t all -j " + ids_ + " -o '%i|%T|%N'").second, reported);
    std::vector<Task> lost;
    for (const auto& t : expected_)
      if (!reported.count(t) && !is_final_state(seen_[t].state)) lost.push_back(t);
    if (!lost.empty()) {
      auto [rc, text] = run_command("sacct -n -P -X -j " + ids_ + " -o JobID,State,NodeList");
      if (rc == 0) absorb(text, reported);
      for (const auto& t : lost) {
        if (reported.count(t)) continue;
        if (++absent_[t] >= 10) seen_[t] = {"UNKNOWN", seen_[t].node};
      }
    }
    for (const auto& t : expected_)
      if (reported.count(t)) absent_.erase(t);
  }

  std::string describe(const Task& t, const Watched& w) const {
    const bool bake = t.first == bake_;
    const std::string state = w.state == "UNKNOWN" ? "ended unseen (in neither squeue nor sacct)" : w.state;
    std::string s = std::string(bake ? "bake task " : "merge task ") + t.first + "_" + std::to_string(t.second) + " (" +
                    (bake ? task_text(plan_, plan_.tasks[t.second], r_.tiles, bool(r_.bake.frames))
                          : "frame " + std::to_string(plan_.merges[t.second].frame)) +
                    ") " + state + " on " + (w.node.empty() ? "no node" : w.node);
    const std::string log = bake ? plan_.bake_log(t.first, t.second) : plan_.merge_log(t.first, t.second);
    return s + "; its log: " + log + tail_of(log, 3);
  }

  std::string unfinished() {
    std::string left;
    for (const auto& t : expected_) {
      auto it = seen_.find(t);
      if (it == seen_.end() || !is_final_state(it->second.state))
        left += "\n  " + std::string(t.first == bake_ ? "bake task " : "merge task ") + t.first + "_" +
                std::to_string(t.second) + " " +
                (it == seen_.end() || it->second.state.empty() ? "not seen yet" : it->second.state);
    }
    return left;
  }

  void fail_unless_completed() {
    std::string failures;
    int cancelled_merges = 0;
    for (const auto& t : expected_) {
      const Watched& w = seen_[t];
      if (is_completed(w.state)) continue;
      if (cancelled_merge(t, w)) {
        ++cancelled_merges;
        continue;
      }
      failures += "\n  " + describe(t, w);
    }
    if (failures.empty() && !cancelled_merges) return;
    if (cancelled_merges)
      failures += "\n  " + std::to_string(cancelled_merges) + " merge task" + (cancelled_merges > 1 ? "s" : "") +
                  " cancelled (a bake task failed, afterok cannot hold)";
    throw BakeError("farm slurm: the bake failed:" + failures +
                    (r_.tiles > 1 ? "\nno frame was merged (the merges wait for every bake task); "
                                  : "\nthe frames of the failed tasks were not written; ") +
                    "fix the cause and run again with resume (--resume): it submits only what is missing");
  }

  const SlurmBake& r_;
  const SlurmPlan& plan_;
  std::string bake_, merge_, ids_;
  std::vector<Task> expected_;
  std::map<Task, Watched> seen_;
  std::map<Task, int> absent_;
  bool merges_cancelled_ = false;
};

std::string submit(const std::string& extra, const std::string& script) {
  auto [rc, text] = run_command("sbatch --parsable " + extra + shell_quote(script));
  std::string id = trim(text);
  id = id.substr(0, id.find(';'));
  if (rc != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw BakeError("farm slurm: sbatch " + script + " failed (exit " + std::to_string(rc) + "): " + trim(text));
  return id;
}

bool is_file(const std::string& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

}  // namespace

std::vector<std::string> vdb_command_words(const BakeJob& job) {
  if (job.model_path.empty() || !is_file(job.model_path))
    throw bad("farm: the model must be a file every node reads; '" + job.model_path + "' is not one");
  std::vector<std::string> w;
  auto add = [&](const char* flag, const std::string& value) { w.insert(w.end(), {flag, value}); };
  if (!job.object.empty()) add("--object", job.object);
  if (job.a) add("--a", numbers17(*job.a));
  if (!job.at.empty()) {
    std::string at;
    for (auto [k, v] : job.at) at += (at.empty() ? "" : ",") + std::to_string(k) + "=" + number17(v);
    add("--at", at);
  }
  if (job.box) add("--bbox", numbers17({job.box->begin(), job.box->end()}));
  if (job.voxel_size) add("--voxel-size", number17(*job.voxel_size));
  if (job.res) add("--res", std::to_string(*job.res));
  add("--band", std::to_string(job.band));
  for (const GridMap& m : job.maps) {
    std::string s;
    for (int k : m.s) s += (s.empty() ? "s" : ",s") + std::to_string(k + 1);
    add("--map", s + "=" + m.name);
  }
  if (job.grids) {
    std::string g;
    for (const std::string& n : *job.grids) g += (g.empty() ? "" : ",") + n;
    add("--grids", g);
  } else if (job.maps.empty() && !job.default_color) {
    add("--grids", "surface,density");  // no colour grid
  }
  if (job.color_name != "color") add("--color-name", job.color_name);
  if (!job.colorspace.empty()) add("--colorspace", job.colorspace);
  if (!job.target_colorspace.empty()) add("--target-colorspace", job.target_colorspace);
  if (!job.ocio_config.empty()) add("--ocio-config", fs::absolute(job.ocio_config).lexically_normal().string());
  if (job.half) w.push_back("--half");
  if (job.eikonal) w.push_back("--eikonal");
  if (job.units != "model units") add("--units", job.units);
  return w;
}

namespace {

// The plan's request from the bake's: paths made absolute (the tasks run elsewhere), the
// work folder beside the output unless given.
SlurmRequest plan_request_of(const SlurmBake& r) {
  const BakeJob& job = r.bake;
  SlurmRequest p;
  p.hfx = fs::absolute(r.hfx).lexically_normal().string();
  p.model = fs::absolute(job.model_path).lexically_normal().string();
  p.output = fs::absolute(job.output).lexically_normal().string();
  p.chdir = r.chdir.empty() ? fs::current_path().string() : r.chdir;
  p.tiles = r.tiles;
  p.per_task = r.per_task;
  p.cpus_per_task = r.cpus_per_task;
  p.merge_cpus_per_task = r.merge_cpus_per_task;
  p.partition = r.partition;
  p.account = r.account;
  p.job_name = r.job_name;
  if (job.frames) {
    p.first_frame = job.frames->first;
    p.last_frame = job.frames->last;
    p.t0 = job.frames->t0;
    p.t1 = job.frames->t1;
  }
  const fs::path out(p.output);
  const fs::path w = r.workdir.empty() ? out.parent_path() / (out.stem().string() + ".farm") : fs::path(r.workdir);
  p.workdir = fs::absolute(w).lexically_normal().string();
  return p;
}

// The scripts written and submitted, the merge array depending on the bake array; the
// submission reported through on_message.
void submit_plan(const SlurmBake& r, const SlurmRequest& request, SlurmBakeResult& result) {
  const SlurmPlan& plan = result.plan;
  std::error_code ec;
  fs::create_directories(plan.log_dir, ec);
  fs::create_directories(request.workdir + "/parts", ec);
  fs::create_directories(fs::path(request.output).parent_path(), ec);
  auto write = [](const std::string& path, const std::string& text) {
    try {
      write_file_atomic(path, text);
    } catch (const std::exception& e) {
      throw BakeError("farm slurm: cannot write " + path + ": " + e.what());
    }
  };
  if (!plan.tasks.empty()) {
    write(plan.bake_script_path, plan.bake_script);
    result.bake_job = submit("", plan.bake_script_path);
  }
  if (!plan.merges.empty()) {
    write(plan.merge_script_path, plan.merge_script);
    try {
      result.merge_job =
          submit(result.bake_job.empty() ? "" : "--dependency=afterok:" + result.bake_job + " ", plan.merge_script_path);
    } catch (...) {
      if (!result.bake_job.empty()) run_command("scancel " + result.bake_job);
      throw;
    }
  }
  if (!r.on_message) return;
  std::string s = "hfx farm: submitted";
  if (!result.bake_job.empty())
    s += " bake array " + result.bake_job + " (" + std::to_string(plan.items.size()) + " items in " +
         std::to_string(plan.tasks.size()) + " tasks)";
  if (!result.merge_job.empty())
    s += std::string(result.bake_job.empty() ? "" : " and") + " merge array " + result.merge_job + " (" +
         std::to_string(plan.merges.size()) + " frames)";
  r.on_message(s + "; logs in " + plan.log_dir);
}

// Every task COMPLETED: every final file must be there.
void check_outputs(const SlurmBake& r, const SlurmPlan& plan) {
  for (const auto& m : plan.merges)
    if (!is_file(m.output))
      throw BakeError("farm slurm: merge of frame " + std::to_string(m.frame) + " COMPLETED but " + m.output +
                      " is missing");
  if (r.tiles == 1)
    for (const auto& it : plan.items)
      if (!is_file(it.path)) throw BakeError("farm slurm: " + it.path + " is missing though its task COMPLETED");
}

}  // namespace

SlurmBakeResult bake_on_slurm(const SlurmBake& r) {
  const BakeJob& job = r.bake;
  if (job.output.empty()) throw bad("farm slurm: no output file; add -o out.vdb");
  if (r.hfx.empty() || !is_file(r.hfx)) throw bad("farm slurm: the hfx binary '" + r.hfx + "' is not a file");
  if (r.tiles > 1 && job.eikonal)
    throw bad("farm slurm: an --eikonal bake cannot be tiled (fast sweeping is not local to a tile)");
  if (!(r.deadline_seconds > 0)) throw bad("farm slurm: the deadline must be a positive number of seconds");

  SlurmRequest plan_request = plan_request_of(r);
  SlurmBakeResult result;
  try {
    result.plan = plan_slurm(plan_request);  // the request's own checks, before the model's
  } catch (const std::invalid_argument& e) {
    throw bad(e.what());
  }

  // Everything the tasks will do is checked here, once: nothing is submitted that would fail
  // on every node. The bounds (over every frame) go to every task: tiles of different grids
  // cannot merge, and a sequence shares one grid.
  const Region region = check_bake(r);
  BakeJob task_job = job;
  if (!job.box) {
    task_job.box = std::array<double, 6>{region.lo[0], region.lo[1], region.lo[2],
                                         region.hi[0], region.hi[1], region.hi[2]};
    if (r.on_message) r.on_message("hfx farm: the bounds, for every task: --bbox " +
                                   numbers17({task_job.box->begin(), task_job.box->end()}));
  }
  result.box = *task_job.box;
  plan_request.vdb_options = vdb_command_words(task_job);

  try {
    if (r.resume) result.plan = plan_slurm(plan_request, is_file);
    else result.plan = plan_slurm(plan_request);
  } catch (const std::invalid_argument& e) {
    throw bad(e.what());
  }
  if (result.plan.tasks.empty() && result.plan.merges.empty()) {
    result.nothing_to_do = true;
    return result;
  }
  if (r.dry_run) return result;

  const auto start = Clock::now();
  submit_plan(r, plan_request, result);
  Watch watch(r, result.plan, result.bake_job, result.merge_job);
  watch.run();
  check_outputs(r, result.plan);
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace hfx::vdb
