/* A C program built against an installed hfx with pkg-config (tests/install/install_test.sh):
 * parses a model with the C API, evaluates points and checks the values. */
#include <hfx/hfx.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static const char kModel[] =
    "ball(x[3], a[1])\n"
    "{\n"
    "  array c[3];\n"
    "  c = [0, 0, 0];\n"
    "  ball = hfSphere(x, c, a[1]);\n"
    "}\n";

int main(void) {
  char error[256] = "";
  if (strcmp(hfx_version_string(), HFX_EXPECTED_VERSION) != 0) {
    fprintf(stderr, "consumer.c: libhfx is %s, expected %s\n", hfx_version_string(), HFX_EXPECTED_VERSION);
    return 1;
  }
  hfx_program* p = hfx_parse("ball.hf", kModel);
  if (!p || !hfx_program_ok(p)) {
    fprintf(stderr, "consumer.c: parse failed: %s\n", p ? hfx_program_diagnostics(p) : "(null)");
    return 1;
  }
  const double a[1] = {2.0};
  hfx_evaluator* e = hfx_evaluator_new(p, hfx_program_default_object(p), a, 1, NULL, 0, error, sizeof error);
  hfx_program_free(p);
  if (!e) {
    fprintf(stderr, "consumer.c: compile failed: %s\n", error);
    return 1;
  }
  /* hfSphere: R^2 - |x - c|^2 */
  const double x[2][3] = {{0, 0, 0}, {1, 1, 1}};
  const double want[2] = {4.0, 1.0};
  int bad = 0;
  for (int i = 0; i < 2; ++i) {
    double f = 0;
    if (hfx_eval(e, x[i], &f, NULL, error, sizeof error) != 1 || fabs(f - want[i]) > 1e-12) {
      fprintf(stderr, "consumer.c: F(%g,%g,%g) = %.17g, expected %g (%s)\n", x[i][0], x[i][1], x[i][2], f, want[i], error);
      bad = 1;
    }
  }
  hfx_evaluator_free(e);
  if (!bad) printf("c consumer ok: F(0,0,0) = 4, F(1,1,1) = 1\n");
  return bad;
}
