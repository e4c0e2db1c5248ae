// A C++ program built against an installed hfx with find_package(hfx): compiles a model with
// hfx::core, evaluates it at a point and samples a slice; checks that the colour module finds
// the installed OCIO config of its own tree.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "hfx/color.h"
#include "hfx/compile.h"
#include "hfx/eval.h"
#include "hfx/program.h"
#include "hfx/sampler.h"

int main() {
  std::vector<hfx::Diagnostic> diags;
  auto program = hfx::Program::parse("ball.hf",
                                     "ball(x[3], a[1]) { array c[3]; c = [0, 0, 0]; ball = hfSphere(x, c, 1); }", diags);
  if (!program) {
    std::fprintf(stderr, "consumer.cpp: parse failed (%zu diagnostics)\n", diags.size());
    return 1;
  }
  auto tape = hfx::compile(*program, 0, hfx::CompileOptions{}, diags);
  if (!tape) {
    std::fprintf(stderr, "consumer.cpp: compile failed\n");
    return 1;
  }
  hfx::ScalarEvaluator ev(tape);
  const double x[3] = {0.5, 0, 0};
  double f = 0;
  if (!ev.eval(x, nullptr, &f, nullptr, nullptr) || std::fabs(f - 0.75) > 1e-12) {
    std::fprintf(stderr, "consumer.cpp: F(0.5,0,0) = %.17g, expected 0.75\n", f);
    return 1;
  }
  hfx::SliceRequest req;
  req.width = req.height = 64;
  req.u0 = req.v0 = -2;
  req.u1 = req.v1 = 2;
  req.at = {0, 0, 0};
  const hfx::Slice slice = hfx::sample_slice(tape, req);
  // The unit disc covers pi/16 of the [-2,2]^2 square: about 804 of 4096 pixels.
  if (slice.stats.inside < 700 || slice.stats.inside > 900) {
    std::fprintf(stderr, "consumer.cpp: %ld pixels inside, expected about 804\n", slice.stats.inside);
    return 1;
  }
  const std::string config = hfx::color::bundled_config_path();
  std::error_code ec;
  if (!std::filesystem::equivalent(config, std::string(HFX_DATA_DIR_EXPECTED) + "/hfx.ocio", ec)) {
    std::fprintf(stderr, "consumer.cpp: the colour module uses %s, not the installed %s/hfx.ocio\n", config.c_str(),
                 HFX_DATA_DIR_EXPECTED);
    return 1;
  }
  hfx::color::Config::load();
  std::printf("c++ consumer ok: F(0.5,0,0) = %g, %ld pixels inside, config %s\n", f, slice.stats.inside, config.c_str());
  return 0;
}
