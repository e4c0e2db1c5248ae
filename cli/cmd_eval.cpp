// `hfx eval MODEL (--at X | --points FILE)`: F and s[] at points, one line each (text) or
// as binary values; the points stream is the core's (hfx/points.h).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "args.h"
#include "common.h"
#include "hfx/start_workers.h"
#include "hfx/atomic_file.h"
#include "hfx/eval.h"
#include "hfx/points.h"
#include "hfx/progress.h"

namespace hfx::cli {

namespace {

struct Evaluation {
  ScalarEvaluator evaluator;
  const std::vector<double>& s_init;
  std::vector<double> s_out;
  std::string line;

  Evaluation(std::shared_ptr<const Tape> tape, const std::vector<double>& s)
      : evaluator(std::move(tape)), s_init(s), s_out(s.size()) {}

  void put(const std::string& text) { std::fputs(text.c_str(), stdout); }

  void point(const double* x) {
    double f = 0;
    RuntimeError err;
    const double* s_in = s_init.empty() ? nullptr : s_init.data();
    if (!evaluator.eval(x, s_in, &f, s_out.empty() ? nullptr : s_out.data(), &err)) {
      put("error: " + runtime_error_text(evaluator.tape(), err.message, err.loc) + "\n");
      return;
    }
    char buf[40];
    line.clear();
    std::snprintf(buf, sizeof buf, "%.17g", f);
    line += buf;
    for (double v : s_out) {
      std::snprintf(buf, sizeof buf, " %.17g", v);
      line += buf;
    }
    line += '\n';
    put(line);
  }
};

// What can be checked before reading the model.
struct EvalOptions {
  std::optional<std::vector<double>> at;
  std::vector<double> s_init;
  PointsFormat in_format = PointsFormat::Text, out_format = PointsFormat::Text;
  int threads = 0;
};

EvalOptions parse_eval_options(const Args& args) {
  EvalOptions o;
  if (auto v = args.get("--at")) o.at = parse_number_list("--at", *v);
  if (auto v = args.get("--s")) o.s_init = parse_number_list("--s", *v);
  auto format_of = [](const char* flag, const std::string& v) {
    PointsFormat f;
    if (!parse_points_format(v, f)) throw usage_error(std::string(flag) + ": '" + v + "' is not a format (text, f64, f32 or npy)");
    return f;
  };
  if (o.at && (args.has("--format") || args.has("--output-format") || args.has("-o") || args.has("--threads")))
    throw usage_error("eval: --format, --output-format, -o and --threads go with --points, not --at");
  if (auto v = args.get("--format")) o.in_format = format_of("--format", *v);
  else if (auto p = args.get("--points"); p && p->size() > 4 && p->compare(p->size() - 4, 4, ".npy") == 0)
    o.in_format = PointsFormat::Npy;
  o.out_format = o.in_format;
  if (auto v = args.get("--output-format")) o.out_format = format_of("--output-format", *v);
  if (auto t = args.get("--threads")) {
    double v;
    if (!parse_number(*t, v) || v < 1 || v > 1024 || v != std::floor(v))
      throw usage_error("--threads: '" + *t + "' must be a whole number 1..1024");
    o.threads = static_cast<int>(v);
  }
  return o;
}

// --points: the file (or stdin) streamed through eval_points to stdout or -o.
int eval_points_file(const Args& args, const EvalOptions& o, const std::shared_ptr<const Tape>& tape,
                     const ObjectInfo& info, double timeout) {
  std::string path = *args.get("--points");
  FILE* in = path == "-" ? stdin : std::fopen(path.c_str(), "rb");
  if (!in) throw model_error("cannot open points file '" + path + "': " + std::strerror(errno));
  struct Closer {
    FILE* f;
    ~Closer() {
      if (f && f != stdin && f != stdout) std::fclose(f);
    }
  } in_closer{in};
  std::optional<AtomicFile> out_file;  // -o: written whole or not at all
  FILE* out = stdout;
  if (auto dest = args.get("-o"); dest && *dest != "-") {
    try {
      check_output(*dest, {args.positionals()[0], path});  // not a folder, the model or the points
      out_file.emplace(*dest);
      out = out_file->c_file();
    } catch (const FileError& e) {
      throw model_error(e.what());
    }
  }

  PointsRequest request;
  request.tape = tape;
  if (args.has("--s")) request.s_init = o.s_init;
  request.object_name = info.name;
  request.input_name = path == "-" ? "<stdin>" : path;
  request.input = o.in_format;
  request.output = o.out_format;
  request.threads = o.threads;
  size_t reported = 0;
  constexpr size_t kShownErrors = 20;
  request.on_point_error = [&](size_t row, const std::string& message) {
    if (reported++ < kShownErrors) std::fprintf(stderr, "hfx: warning: row %zu: error: %s\n", row, message.c_str());
  };
  TimeLimit time_limit(Progress{}, timeout);
  request.progress = time_limit.progress();
  PointsStats written;
  request.written = &written;
  try {
    eval_points(request, in, out);
  } catch (const PointsError& e) {
    throw model_error(e.what());
  } catch (const Cancelled&) {
    // Printed lines cannot be taken back: say how far the run got.
    if (!out_file && time_limit.expired()) {
      std::fflush(out);
      char secs[32];
      std::snprintf(secs, sizeof secs, "%g", timeout);
      const std::string how_far =
          written.points == 0 ? "before any result was written"
                              : "after " + std::to_string(written.points) +
                                    " points (their results, written above, are whole; the points after them were "
                                    "not evaluated)";
      throw model_error("the operation did not finish within its time limit of " + std::string(secs) +
                        " s and was stopped " + how_far + "; raise the limit with --timeout SECONDS or leave it out");
    }
    time_limit.translate();
  }
  if (reported > kShownErrors)
    std::fprintf(stderr, "hfx: warning: %zu more rows with runtime errors (written as F = -inf, s = 0)\n",
                 reported - kShownErrors);
  if (out_file) {
    try {
      out_file->commit();
    } catch (const FileError& e) {
      throw model_error(e.what());
    }
  }
  return kExitOk;
}

int run_eval(const std::vector<std::string>& words) {
  Args args("eval", words,
            std::vector<OptionSpec>{{"--object"}, {"--a"}, {"--s"}, {"--points"}, {"--at"}, {"--format"},
                                    {"--output-format"}, {"-o", true, "--output"}, {"--threads"}, {"--colorspace"},
                                    {"--ocio-config"}, {"--timeout"}} +
                compile_limit_options());
  if (args.positionals().size() != 1)
    throw usage_error("eval: give exactly one model; usage: hfx eval MODEL (--at x1,x2,... | --points FILE)");
  if (args.has("--points") == args.has("--at"))
    throw usage_error("eval: give either --at x1,x2,... or --points FILE (one of the two)");
  EvalOptions o = parse_eval_options(args);

  const double timeout = timeout_seconds(args);
  if (args.has("--points")) start_workers(o.threads);  // the other threads start while the model is read
  Model model = load_model(args.positionals()[0], args);
  int object = select_object(model, args.get("--object"));
  const ObjectInfo& info = model.program->objects()[object];
  if (args.has("--s") && static_cast<int>(o.s_init.size()) != info.s_dim)
    throw usage_error("--s: object '" + info.name + "' has " +
                      (info.s_dim == 0 ? std::string("no s[]") : "s[" + std::to_string(info.s_dim) + "]") + " but " +
                      std::to_string(o.s_init.size()) + " values were given");
  if (o.at && static_cast<int>(o.at->size()) != info.x_dim)
    throw usage_error("--at: object '" + info.name + "' has x[" + std::to_string(info.x_dim) + "] but " +
                      std::to_string(o.at->size()) + " coordinates were given");

  auto tape = compile_object(model, object, args);
  o.s_init.resize(static_cast<size_t>(tape->s_dim), 0.0);
  if (!o.at) return eval_points_file(args, o, tape, info, timeout);
  Evaluation eval(tape, o.s_init);
  eval.point(o.at->data());
  return kExitOk;
}

}  // namespace

const Command kEvalCommand = {
    "eval", "evaluate F and s[] of an object at points",
    "usage: hfx eval MODEL [--object NAME] [--a v1,v2,...] [--s v1,v2,...]\n"
    "                      [--colorspace NAME] [--ocio-config FILE]\n"
    "                      (--at x1,x2,... | --points FILE|- [--format FMT] [--output-format FMT]\n"
    "                       [-o FILE] [--threads N])\n\n"
    "Prints one line per point: F, then s[1..k] (when the object declares s[]), each with\n"
    "17 significant digits; a point with a runtime error gives a line `error: message at\n"
    "file:line:col` (the exit status stays 0). Points are evaluated in batches on every\n"
    "core and printed in their order; the values are the scalar reference evaluator's.\n\n"
    "  --object NAME  the object (case-insensitive; default: my_model, else the first)\n"
    "  --a LIST       the object's a[] values, exactly a_dim of them (default: zeros)\n"
    "  --s LIST       the values s[] starts with at every point (default: zeros)\n"
    "  --at LIST      one point, x_dim coordinates\n"
    "  --points FILE  points, one per line, numbers separated by blanks or commas;\n"
    "                 `#` comments and blank lines are skipped; `-` reads stdin\n"
    "  --format FMT   the points' format: text (default), f64 or f32 (raw little-endian,\n"
    "                 x_dim values a point), npy (a (n, x_dim) array of <f8 or <f4; the\n"
    "                 default for a FILE ending in .npy); also the output's format\n"
    "  --output-format FMT  the results' format when it differs: text; f64 / f32 (1 + s_dim\n"
    "                 values a point); npy (a (n, 1 + s_dim) array of <f8). In a binary\n"
    "                 output a point with a runtime error is F = -inf, s = 0, and its\n"
    "                 message goes to stderr\n"
    "  -o FILE        write the results to FILE (atomically) instead of stdout\n"
    "  --threads N    worker threads (default: all cores)\n"
    "  --colorspace NAME  the colour space the model's colours are authored in, which its Lab\n"
    "                 and OkLab functions and blends read (default: the model's `-- colorspace:`\n"
    "                 line, else sRGB; docs/color.md)\n"
    "  --ocio-config FILE the OCIO config (default: $OCIO, else the bundled hfx.ocio)\n"
    "  --timeout SECONDS  stop after this long with an error (default: none); with -o nothing\n"
    "                 is written, on stdout the lines printed before stay\n"
    "  --loop-limit N, --compile-limit N, --tape-limit N, --max-input BYTES\n"
    "                 the limits of evaluation and compiling (docs/robustness.md)\n",
    run_eval};

}  // namespace hfx::cli
