// `hfx pov MODEL -o model.inc`: a POV-Ray 3.7 include with the model's functions (SDL or
// df3 bakes) and macros for an isosurface, a pigment and the animated spreadsheet.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "args.h"
#include "common.h"
#include "hfx/region.h"
#include "hfx/color.h"
#include "hfx/povray.h"
#include "hfx/povray_job.h"
#include "progress.h"

namespace hfx::cli {

namespace {

int parse_whole(const std::string& flag, const std::string& text, int lo, int hi) {
  double v;
  if (!parse_number(text, v) || v != std::floor(v) || v < lo || v > hi)
    throw usage_error(flag + ": '" + text + "' must be a whole number in " + std::to_string(lo) + ".." +
                      std::to_string(hi));
  return static_cast<int>(v);
}

// "s1,s2,s3=color,s4=opacity" -> 0-based indices.
void parse_map(const std::string& text, int s_dim, int color[3], int& opacity) {
  std::vector<std::string> names;
  size_t start = 0;
  bool any = false;
  while (start <= text.size()) {
    size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    size_t eq = item.find('=');
    names.push_back(item.substr(0, eq));
    if (eq != std::string::npos) {
      std::string role = item.substr(eq + 1);
      std::vector<int> idx;
      for (const std::string& n : names) {
        double k;
        if (n.size() < 2 || (n[0] != 's' && n[0] != 'S') || !parse_number(n.substr(1), k) || k != std::floor(k) ||
            k < 1 || k > s_dim)
          throw usage_error("--map: '" + n + "' is not an attribute of this object; give s1..s" +
                            std::to_string(s_dim) + " (e.g. --map s1,s2,s3=color,s4=opacity)");
        idx.push_back(static_cast<int>(k) - 1);
      }
      if (role == "color" || role == "colour") {
        if (idx.size() != 3) throw usage_error("--map: color takes three attributes (e.g. s1,s2,s3=color)");
        std::copy(idx.begin(), idx.end(), color);
      } else if (role == "opacity") {
        if (idx.size() != 1) throw usage_error("--map: opacity takes one attribute (e.g. s4=opacity)");
        opacity = idx[0];
      } else {
        throw usage_error("--map: unknown role '" + role + "'; use color or opacity (e.g. s1,s2,s3=color,s4=opacity)");
      }
      names.clear();
      any = true;
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (!names.empty() || !any)
    throw usage_error("--map: '" + text + "' must be groups like s1,s2,s3=color and s4=opacity");
}

// The job's options that do not depend on the object.
pov::IncludeJob job_from_options(const Args& args, const std::string& out_path) {
  std::string mode = args.get("--mode").value_or("auto");
  if (mode != "sdl" && mode != "df3" && mode != "auto")
    throw usage_error("--mode: '" + mode + "' is not one of sdl, df3, auto");
  pov::IncludeJob job;
  job.path = out_path;
  job.mode = mode == "sdl" ? pov::ModeChoice::Sdl : mode == "df3" ? pov::ModeChoice::Df3 : pov::ModeChoice::Auto;
  job.prefix = args.get("--name").value_or(pov::default_prefix(out_path));
  if (!pov::valid_prefix(job.prefix))
    throw usage_error("--name: '" + job.prefix +
                      "' must be a POV-Ray identifier: a letter, then letters, digits or _ (at most 32)");
  if (auto r = args.get("--res")) job.df3_res = parse_whole("--res", *r, 8, 1024);
  if (auto r = args.get("--gradient-res")) job.gradient_res = parse_whole("--gradient-res", *r, 8, 512);
  if (auto b = args.get("--gradient-band")) job.gradient_band_cells = parse_whole("--gradient-band", *b, 1, 512);
  if (auto t = args.get("--threads")) job.threads = parse_whole("--threads", *t, 1, 1024);
  if (auto b = args.get("--bbox")) job.box = parse_bbox(*b);
  job.color_space = args.get("--colorspace").value_or("");
  job.ocio_config = args.get("--ocio-config").value_or("");
  return job;
}

// The options checked against the compiled object: --at for x[4..] (df3 bakes and the
// default frame) and --map (else s1..s3 as colour when there are three attributes or more).
void set_object_options(const Args& args, const ObjectInfo& info, pov::IncludeJob& job) {
  const Tape& tape = *job.tape;
  if (tape.x_dim < 3)
    throw model_error("pov: object '" + info.name + "' has x[" + std::to_string(tape.x_dim) +
                      "]; POV-Ray's isosurfaces need three coordinates (x, y, z): declare the object with x[3]");
  job.at.assign(tape.x_dim, 0.0);
  for (auto [k, v] : parse_at_lists(args.all("--at"), "4=0.5")) {
    if (k < 4 || k > tape.x_dim)
      throw usage_error("--at: coordinate " + std::to_string(k) + " cannot be fixed; object '" + info.name + "' has x[" +
                        std::to_string(tape.x_dim) + "] and x[1..3] are POV-Ray's x, y, z (fix 4.." +
                        std::to_string(tape.x_dim) + ")");
    job.at[static_cast<size_t>(k) - 1] = v;
    job.fixed.resize(tape.x_dim, 0);
    job.fixed[static_cast<size_t>(k) - 1] = 1;
  }
  if (auto m = args.get("--map")) {
    if (tape.s_dim == 0) throw usage_error("--map: object '" + info.name + "' declares no s[] attributes");
    parse_map(*m, tape.s_dim, job.color, job.opacity);
    job.default_color = false;
  }
}

// What was written, on stderr.
void report_include(const pov::IncludeJob& job, const pov::IncludeOutcome& r) {
  const pov::IncludeReport& rep = r.report;
  if (r.region.source == Region::Found && r.frames > 1)
    std::cerr << "hfx pov: the box covers " << r.frames << " frames of x[4.." << job.tape->x_dim << "]\n";
  if (r.region.source == Region::Fallback)
    std::cerr << "hfx pov: intervals cannot bound the object; using the model's '-- bounds:' comment\n";
  else if (r.region.source == Region::Found)
    std::cerr << "hfx pov: " << r.region.description << "\n";
  if (job.mode == pov::ModeChoice::Auto && r.mode == pov::Mode::Df3)
    std::cerr << "hfx pov: auto chose df3: " << r.why_df3 << "\n";
  if (rep.errors > 0)
    std::cerr << "hfx: warning: " << rep.errors
              << " grid points had runtime errors (baked as outside); the first: " << rep.first_error << "\n";
  std::cerr << "hfx pov: wrote " << rep.files.size() << " file" << (rep.files.size() == 1 ? "" : "s") << " ("
            << (r.mode == pov::Mode::Sdl ? "sdl" : "df3");
  if (r.mode == pov::Mode::Sdl) std::cerr << ", " << rep.functions << " functions, call chain " << rep.chain;
  std::cerr << ", max_gradient " << rep.max_gradient << ")";
  if (!rep.color_note.empty()) std::cerr << "; colour: " << rep.color_note;
  std::cerr << "\n";
}

int run_pov(const std::vector<std::string>& words) {
  Args args("pov", words,
            std::vector<OptionSpec>{{"-o", true, "--output"},
             {"--object"},
             {"--a"},
             {"--name"},
             {"--mode"},
             {"--bbox"},
             {"--res"},
             {"--gradient-res"},
             {"--gradient-band"},
             {"--map"},
             {"--colorspace"},
             {"--ocio-config"},
             {"--at"},
             {"--threads"},
             {"--quiet", false},
             {"--progress", false},
             {"--timeout"}} +
                compile_limit_options());
  if (args.positionals().size() != 1)
    throw usage_error("pov: give exactly one model; usage: hfx pov MODEL -o model.inc");
  auto out_path = args.get("-o");
  if (!out_path || out_path->empty()) throw usage_error("pov: no output file; add -o model.inc");
  pov::IncludeJob job = job_from_options(args, *out_path);

  Model model = load_model(args.positionals()[0], args);
  int object = select_object(model, args.get("--object"));
  job.tape = compile_object(model, object, args);
  job.model_name = model.path;
  job.model_text = model.program->source().text();
  job.declared_colorspace = model.program->declared_colorspace();
  set_object_options(args, model.program->objects()[object], job);

  pov::IncludeOutcome r;
  ProgressBar bar("hfx pov", progress_mode(args));
  bar.begin(job.path);
  job.progress = bar.progress(&cancel_on_signals());
  TimeLimit limit(job.progress, timeout_seconds(args));  // --timeout
  job.progress = limit.progress();
  try {
    try {
      r = pov::make_include(job);
    } catch (const Cancelled&) {
      limit.translate();
    }
  } catch (const RegionError& e) {
    bar.end();
    throw CliError(e.kind == RegionError::Unbounded || e.kind == RegionError::BadRequest ||
                           e.kind == RegionError::TooManyPoints
                       ? kExitUsage
                       : kExitModel,
                   e.what());
  } catch (const color::ColorError& e) {
    bar.end();
    throw usage_error(e.what());
  } catch (const pov::PovError& e) {
    bar.end();
    throw model_error(e.what());
  } catch (const Cancelled&) {
    bar.end();
    std::error_code ec;
    std::cerr << "hfx pov: cancelled; " << job.path << " was not written"
              << (std::filesystem::exists(job.path, ec) ? " (the old file is kept)" : "") << "\n";
    return kExitCancelled;
  }
  bar.end();
  report_include(job, r);
  return kExitOk;
}

}  // namespace

const Command kPovCommand = {
    "pov", "write a POV-Ray 3.7 include (isosurface and pigment) for an object",
    "usage: hfx pov MODEL -o model.inc [--object NAME] [--a LIST] [--name PREFIX]\n"
    "               [--mode sdl|df3|auto] [--bbox x0,y0,z0,x1,y1,z1] [--res N]\n"
    "               [--map s1,s2,s3=color,s4=opacity] [--colorspace NAME] [--at k=v,...]\n\n"
    "Writes an include that declares PREFIX_F(x,y,z) (POV-Ray's sign: < 0 inside; with t\n"
    "and further coordinates for models of more than three), PREFIX_s1.. for the attributes,\n"
    "PREFIX_R/G/B (colour in POV-Ray's linear space) and PREFIX_T (transmit), and the macros\n"
    "PREFIX_Isosurface(), PREFIX_Pigment(), PREFIX_Texture() (t bound to clock),\n"
    "PREFIX_IsosurfaceAt(T) and, for 6-D models, PREFIX_Spreadsheet(Rows, Cols, X5a, X5b,\n"
    "X6a, X6b, Spacing). Scenes use global_settings { assumed_gamma 1 }. See docs/povray.md.\n\n"
    "  -o, --output FILE  the include to write (atomically); df3 files go beside it\n"
    "  --object NAME      the object (default: my_model, else the first)\n"
    "  --a LIST           the object's a[] values (default: zeros)\n"
    "  --name PREFIX      the names' prefix (default: from the output file name)\n"
    "  --mode MODE        sdl: POV-Ray functions (POV-Ray evaluates the model itself);\n"
    "                     df3: F and attributes baked to 16-bit density files; auto (default):\n"
    "                     sdl when the model has an SDL form, else df3 (the reason on stderr)\n"
    "  --bbox LIST        the isosurface's contained_by box (default: found by interval culling)\n"
    "  --res N            df3 points along the box's longest side (default 128)\n"
    "  --gradient-res N   grid for measuring max_gradient (default 128)\n"
    "  --gradient-band N  sdl: the isosurface function is flat beyond N cells of that grid from\n"
    "                     the surface (default 8); max_gradient holds for it in the whole box\n"
    "  --map GROUPS       attributes as colour and opacity (default: s1,s2,s3=color when the\n"
    "                     object has three or more attributes)\n"
    "  --colorspace NAME  the colour space of the model's colours (default: the model's\n"
    "                     '-- colorspace:' line, else sRGB); converted to scene-linear by OCIO\n"
    "  --ocio-config FILE an OCIO config instead of $OCIO or the bundled hfx.ocio\n"
    "  --at k=v,...       fix x[4..] (k >= 4) for df3 bakes, the macros' default x[5..] and\n"
    "                     the max_gradient measurement (else over 0..1 for each, clock's range)\n"
    "  --threads N        threads for sampling (default: all cores)\n"
    "  --progress         show the progress bar even when stderr is not a terminal\n"
    "  --quiet            no progress bar (default: one on a terminal after a second)\n"
    "  --timeout SECONDS  stop after this long with an error, writing nothing (default: none)\n"
    "  --loop-limit N, --compile-limit N, --tape-limit N, --max-input BYTES\n"
    "                     the limits of evaluation and compiling (docs/robustness.md)\n",
    run_pov};

}  // namespace hfx::cli
