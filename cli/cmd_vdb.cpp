// `hfx vdb MODEL -o out.vdb`: bake an object into OpenVDB grids (level set, fog, attributes),
// one file, or one per frame of a time-dependent model.
#include <algorithm>
#include <array>
#include <cctype>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <tuple>
#include <cstdio>
#include <iostream>
#include <optional>

#include "args.h"
#include "common.h"
#include "hfx/start_workers.h"
#include "vdb_commands.h"
#include "vdb_job_options.h"
#include "hfx/bounds.h"
#include "hfx/region.h"
#include "hfx/color.h"
#include "hfx/sampler.h"
#include "hfx/version.h"
#include "hfx/vdb/bake.h"
#include "hfx/vdb/job.h"
#include "progress.h"

namespace hfx::cli {

namespace {

// What a cancelled bake kept: "cancelled; out.vdb was not written (the old file is kept)", or
// for a sequence the frames finished.
std::string cancelled_text(const vdb::BakeJob& job, const std::vector<std::string>& written) {
  auto kept = [](const std::string& path) {
    std::error_code ec;
    return std::filesystem::exists(path, ec) ? " (the old file is kept)" : "";
  };
  auto path_of = [&](const std::string& p) { return job.tile ? vdb::tile_path(p, job.tile->index, job.tile->count) : p; };
  if (!job.frames) return "cancelled; " + path_of(job.output) + " was not written" + kept(path_of(job.output));
  const int first = job.frames->first, last = job.frames->last, next = first + int(written.size());
  std::string s = "cancelled; ";
  if (written.empty()) s += "no frame was written";
  else if (written.size() == 1) s += "frame " + std::to_string(first) + " was written (" + written[0] + ")";
  else
    s += "frames " + std::to_string(first) + ".." + std::to_string(next - 1) + " were written (" + written.front() +
         " .. " + written.back() + ")";
  if (next <= last) {
    const std::string path = path_of(vdb::frame_path(job.output, next));
    s += next == last ? "; frame " + std::to_string(next) + " was not" : "; frames " + std::to_string(next) + ".." + std::to_string(last) + " were not";
    s += " (" + path + " not written" + kept(path) + ")";
  }
  return s;
}

// --tile i/N, 1-based.
vdb::Tile parse_tile(const std::string& t) {
  size_t slash = t.find('/');
  double i, n;
  if (slash == std::string::npos || !parse_number(t.substr(0, slash), i) || !parse_number(t.substr(slash + 1), n) ||
      i != std::floor(i) || n != std::floor(n) || n < 1 || n > vdb::kMaxTiles || i < 1 || i > n)
    throw usage_error("--tile: '" + t + "' must be i/N, tile i (1-based) of N, with 1 <= i <= N <= " +
                      std::to_string(vdb::kMaxTiles) + " (e.g. --tile 3/8)");
  return vdb::Tile{static_cast<int>(i), static_cast<int>(n)};
}

// A written frame's warnings, its line, and with --stats its figures.
void report_frame(const vdb::BakeJob& job, const vdb::FrameResult& fr, const Tape& tape, double parse_ms, bool stats) {
  const vdb::BakeStats& st = fr.stats;
  if (st.sample.errors > 0) {
    std::cerr << "hfx: warning: " << st.sample.errors << " grid points had runtime errors (baked as outside)";
    if (!st.first_error.empty()) std::cerr << "; the first: " << runtime_error_text(tape, st.first_error, st.first_error_loc);
    std::cerr << "\n";
  }
  if (st.attribute_errors > 0)
    std::cerr << "hfx: warning: " << st.attribute_errors << " of " << st.attribute_points
              << " attribute evaluations had runtime errors (written as 0)\n";
  if (job.frames && st.surface_voxels == 0)
    std::cerr << "hfx: warning: frame " << fr.frame << " (x[4] = " << fr.time << ") has no surface in the box\n";
  std::string grids;
  for (const vdb::GridSummary& g : st.grids) grids += (grids.empty() ? "" : ", ") + g.name + " (" + g.type + ")";
  const BoxRequest& box = fr.box;
  std::cerr << "hfx: wrote " << fr.path << ": " << grids << "; " << box.nx << "x" << box.ny << "x" << box.nz
            << " points of " << box.h << "\n";
  if (!stats) return;
  char line[512];
  std::snprintf(line, sizeof line,
                "frame=%d surface_voxels=%ld blocks=%ld culled=%ld leaves=%ld tape=%zu tape_mean=%.1f errors=%ld "
                "attr_points=%ld attr_errors=%ld parse_ms=%.2f sample_ms=%.2f rebuild_ms=%.2f attr_ms=%.2f "
                "write_ms=%.2f total_ms=%.2f voxels_per_s=%.3g\n",
                fr.frame, st.surface_voxels, st.sample.blocks, st.sample.culled, st.sample.leaves, tape.size(),
                st.sample.tape_mean, st.sample.errors, st.attribute_points, st.attribute_errors, parse_ms,
                st.sample_ms, st.rebuild_ms, st.attribute_ms, st.write_ms, st.total_ms,
                st.total_ms > 0 ? st.surface_voxels / (st.total_ms / 1000) : 0.0);
  std::cerr << line;
}

int run_vdb(const std::vector<std::string>& words) {
  std::vector<OptionSpec> specs = vdb_job_option_specs() + compile_limit_options();
  specs.insert(specs.end(),
               {{"--threads"}, {"--tile"}, {"--stats", false}, {"--quiet", false}, {"--progress", false}, {"--timeout"},
                {"--resume", false}, {"--no-space-check", false}, {"--max-memory"}});
  Args args("vdb", words, specs);
  if (args.positionals().size() != 1)
    throw usage_error("vdb: give exactly one model; usage: hfx vdb MODEL -o out.vdb (--voxel-size H | --res N)");
  auto out_path = args.get("-o");
  if (!out_path || out_path->empty()) throw usage_error("vdb: no output file; add -o out.vdb");

  vdb::BakeJob job = vdb_job_from_args(args);
  if (auto t = args.get("--threads")) job.threads = whole_number("--threads", *t, 1, 1024);
  if (auto t = args.get("--tile")) job.tile = parse_tile(*t);
  job.resume = args.has("--resume");
  job.space_check = !args.has("--no-space-check");
  job.max_memory = parse_max_memory(args.get("--max-memory"));
  const ProgressMode mode = progress_mode(args);

  auto parse_start = std::chrono::steady_clock::now();
  start_workers(job.threads);  // the other threads start while the model is read
  Model model = load_model(args.positionals()[0], args);
  double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - parse_start).count();
  job.program = model.program;
  job.compile_options = compile_limits(args);
  job.model_path = model.path;
  job.on_diagnostic = [&](const Diagnostic& d) { std::cerr << format_for_terminal(model.program->source(), d); };

  ProgressBar bar("hfx vdb", mode);
  std::atomic<bool>& stop = cancel_on_signals();
  job.progress = bar.progress(&stop);
  job.on_bounds = [&](const std::string& line) {
    bar.end();
    std::cerr << "hfx: " << line << "\n";
  };
  job.on_frame_start = [&](size_t index, size_t count, int, const std::string& path) {
    bar.begin(count > 1 ? "frame " + std::to_string(index + 1) + "/" + std::to_string(count) + " " + path : path);
  };
  std::vector<std::string> written;
  job.on_frame_kept = [&](const vdb::FrameResult& fr) {
    bar.end();
    written.push_back(fr.path);
    std::cerr << "hfx: kept " << fr.path << " (--resume: the same bake is there)\n";
  };
  job.on_frame = [&](const vdb::FrameResult& fr, const vdb::BakeJobResult& so_far) {
    bar.end();
    written.push_back(fr.path);
    report_frame(job, fr, *so_far.tape, load_ms + so_far.parse_ms, args.has("--stats"));
  };
  TimeLimit limit(job.progress, timeout_seconds(args));  // --timeout
  job.progress = limit.progress();
  try {
    try {
      vdb::bake(job);
    } catch (const Cancelled&) {
      limit.translate();
    }
  } catch (const Cancelled&) {
    bar.end();
    std::cerr << "hfx vdb: " << cancelled_text(job, written) << "\n";
    return kExitCancelled;
  } catch (const vdb::BakeError& e) {
    bar.end();
    throw CliError(e.kind == vdb::BakeError::BadRequest ? kExitUsage : kExitModel, e.what());
  }
  return kExitOk;
}

}  // namespace

const Command kVdbCommand = {
    "vdb", kVdbSummary,
    "usage: hfx vdb MODEL -o out.vdb (--voxel-size H | --res N) [--bbox x0,y0,z0,x1,y1,z1]\n"
    "               [--object NAME] [--a LIST] [--grids LIST] [--map s1,s2,s3=color --map s4=NAME ...]\n"
    "               [--color-name NAME] [--half] [--colorspace IN] [--target-colorspace OUT]\n"
    "               [--frames F0:F1 [--time T0:T1]] [--at k=v,...] [--band N] [--tile i/N]\n"
    "               [--threads N] [--resume] [--max-memory SIZE] [--no-space-check] [--stats]\n"
    "               [--quiet | --progress]\n\n"
    "Samples the object on a regular grid (interval culling, pruned tapes, all cores; only\n"
    "the blocks near the surface are evaluated) and writes an OpenVDB file atomically:\n"
    "  surface   narrow-band level set (negative inside, redistanced)\n"
    "  density   fog volume: 0 outside, 1 inside, a ramp across the band's inner half\n"
    "  color     Vec3f colour from s[1..3] in the target scene-linear space\n"
    "  NAME      one grid per other --map, on the band, extended off the surface\n"
    "Grid points with runtime errors are baked as outside; attributes there are 0.\n"
    "Ctrl-C (SIGINT, SIGTERM) stops the bake, the write too: no file and no temporary file\n"
    "is left, an old file is kept, exit 130. A full disk is an error, the old file kept.\n\n"
    "  -o, --output FILE        the .vdb to write (a frame sequence: out.vdb -> out.0001.vdb,\n"
    "                           or a run of # in the name: out.####.vdb)\n"
    "  --voxel-size H           grid spacing in model units, or\n"
    "  --res N                  N voxels along the box's longest side\n"
    "  --bbox x0,y0,z0,x1,y1,z1 the box to bake (grown by band+1 voxels on every side);\n"
    "                           default: the object's bounds found by interval culling\n"
    "  --object NAME            the object (default: my_model, else the first)\n"
    "  --a LIST                 the object's a[] values\n"
    "  --grids LIST             the grids to write, e.g. surface,color (default: surface,\n"
    "                           density and every mapped grid)\n"
    "  --map LIST=NAME          attributes to a grid: three make a Vec3f grid, one a float\n"
    "                           grid; 'color' is the colour (default: s1,s2,s3=color when the\n"
    "                           object has s[3] or more)\n"
    "  --color-name NAME        the colour grid's name: color (Blender, default) or Cd (Houdini)\n"
    "  --colorspace IN          the space s[1..3] are authored in (default: the model's\n"
    "                           `-- colorspace:` line, else sRGB)\n"
    "  --target-colorspace OUT  the space written (default lin_rec709; e.g. ACEScg)\n"
    "  --ocio-config FILE       the OCIO config (default: $OCIO, else the bundled hfx.ocio)\n"
    "  --half                   store float grids as 16-bit halves\n"
    "  --frames F0:F1           one file per frame, with x[4] (time) from --time T0:T1\n"
    "                           (default 0:1) spread evenly over the frames\n"
    "  --at k=v,...             fix the coordinates beyond x[3] (default 0), e.g. 5=0.5,6=1\n"
    "  --band N                 the level set's half width in voxels (default 3)\n"
    "  --eikonal                exact distances by fast sweeping (CSG edges; 5-10x slower than\n"
    "                           the default first-order |F|/|grad F|)\n"
    "  --tile i/N               bake only tile i (1-based) of N region tiles of the grid, for\n"
    "                           farms: writes out.tileIofN.vdb (each frame's: out.0001.tile3of8.vdb);\n"
    "                           hfx vdb-merge joins the N tiles into the one-piece bake, exactly\n"
    "  --units NAME             what one model unit is, for the metadata (e.g. m, cm)\n"
    "  --threads N              worker threads (default: all cores)\n"
    "  --resume                 keep every file that exists and carries this bake's id\n"
    "                           (hfx_bake_id: same model, options, grid and frame), bake the rest:\n"
    "                           a killed sequence goes on where it stopped\n"
    "  --max-memory SIZE        refuse a bake whose memory, estimated before it starts, exceeds\n"
    "                           SIZE (e.g. 64G; default: 80% of this machine's memory)\n"
    "  --no-space-check         write even when the file's upper estimate exceeds the free\n"
    "                           space (a full disk is still an error; the old file is kept)\n"
    "  --progress               show the progress bar even when stderr is not a terminal\n"
    "  --quiet                  no progress bar (default: one on a terminal after a second)\n"
    "  --stats                  one line of key=value figures per file on stderr\n"
    "  --timeout SECONDS  stop after this long with an error, writing nothing (default: none)\n"
    "  --loop-limit N, --compile-limit N, --tape-limit N, --max-input BYTES\n"
    "                     the limits of evaluation and compiling (docs/robustness.md)\n",
    run_vdb};

}  // namespace hfx::cli
