// Library calls expanded into ops (compile/lower.cpp) agree bit for bit with the native
// kernels: values, sentinels and error messages; the expansions leave no Call behind, and
// the batch and interval evaluators agree with the scalar one on the expanded tapes.
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "hfx/batch.h"
#include "hfx/compile.h"
#include "hfx/interval.h"
#include "hfx/library.h"
#include "test_util.h"

using namespace hfx;
using namespace hfx::test;

namespace {

struct Case {
  const char* fn;    // the function that must be expanded
  const char* body;  // statements of my_model(x[3], a[1]); the last one assigns my_model
  double box = 2.5;  // points uniform in [-box, box]^3
  const char* head = "my_model(x[3], a[1])";
  bool stays_native = false;  // an error certain at compile time: the native call reports it
};

std::string model(const Case& c) {
  return std::string(c.head) + "\n{\n" + c.body + "\n}\n";
}

int calls_of(const Tape& t, int fn) {
  int n = 0;
  for (const Instr& in : t.code) n += in.op == Op::Call && in.a == fn;
  return n;
}

// Data-dependent radii, centres and sizes come from x so that both branches of every
// sentinel/error test are reached; "wrong size" variants give the sentinel.
const Case kCases[] = {
    {"hfSphere", "array c[3]; c[1] = 0.5; c[2] = x[2] * 0.3; c[3] = -0.25;\n my_model = hfSphere(x, c, 1.5 + 0.1 * x[3]);"},
    {"hfSphere", "array c[3]; c = [0.5, 0, -0.25];\n my_model = hfSphere(x, c, 1.5);"},
    {"hfSphere", "array c[2]; c = [0.5, 0];\n my_model = hfSphere(x, c, 1.5);"},
    {"hfSphere", "array c[4], y[4]; c = [0.5, 0, 1, 2]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; y[4] = 0;\n my_model = hfSphere(y, c, 1.5) + hfSphere(x, c, 1);"},
    {"hfEllipsoid", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfEllipsoid(x, c, 1.5, 0.7 + x[1], floor(x[2]) * 0.5);"},
    {"hfEllipsoid", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfEllipsoid(x, c, 1.5, 0.7, 1.2);"},
    {"hfCylinderX", "array c[3]; c[1] = 0.1; c[2] = 0.2; c[3] = 0.3 * x[1];\n my_model = hfCylinderX(x, c, 1.1);"},
    {"hfCylinderY", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfCylinderY(x, c, x[3]);"},
    {"hfCylinderZ", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfCylinderZ(x, c, 0.9);"},
    {"hfEllCylX", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfEllCylX(x, c, 1.2, floor(x[1]));"},
    {"hfEllCylY", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfEllCylY(x, c, 1.2, 0.6);"},
    {"hfEllCylZ", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfEllCylZ(x, c, x[3], 0.6);"},
    {"hfTorusX", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfTorusX(x, c, 1.5, 0.4 + 0.1 * x[2]);"},
    {"hfTorusY", "array c[3]; c = [0, -0.5, 0];\n my_model = hfTorusY(x, c, 1.5, 0.5);"},
    {"hfTorusZ", "array c[3]; c[1] = 0.1; c[2] = x[1]; c[3] = 0.3;\n my_model = hfTorusZ(x, c, x[3], 0.5);"},
    {"hfBlock", "array v[3]; v = [-1, -0.5, -0.8];\n my_model = hfBlock(x, v, 2, 1.5, 1.2);"},
    {"hfBlock", "array v[3]; v[1] = -1; v[2] = -0.5 * x[1]; v[3] = -0.8;\n my_model = hfBlock(x, v, floor(x[2]), 1.5, x[3] + 1);"},
    {"hfBlock", "array v[5]; v = [-1, -0.5, -0.8, 0, 0];\n my_model = hfBlock(x, v, 1, 1, 1);"},
    {"hfBlock", "array v[2]; v = [-1, -0.5];\n my_model = hfBlock(x, v, 1, 1, 1);"},
    {"hfConeX", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfConeX(x, c, 0.5);"},
    {"hfConeY", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfConeY(x, c, floor(x[1]));"},
    {"hfConeZ", "array c[3]; c = [0.1, 0.2, 0.3];\n if (x[2] > 0) then r = hfConeZ(x, c, floor(x[1])); else r = 1; endif;\n my_model = r;"},
    {"hfEllConeX", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfEllConeX(x, c, 0.5, floor(x[3]));"},
    {"hfEllConeY", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfEllConeY(x, c, 0.5, 0.8);"},
    {"hfEllConeZ", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfEllConeZ(x, c, floor(x[2]), 0.8);"},
    {"hfSuperell", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfSuperell(x, c, 1.5, 1.2, 1, 0.5, 0.3);"},
    {"hfSuperell", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfSuperell(x, c, 1.5, 1.2, floor(x[1]), 0.5 + 0.2 * x[2], 1.5);"},
    {"hfBlobby", "array x0[2], y0[2], z0[2], a0[2], b0[2]; x0 = [0, 1]; y0 = [0, 0.5]; z0 = [0, -0.5]; a0 = [1, 2]; b0 = [1.5, 1];\n my_model = hfBlobby(x, x0, y0, z0, a0, b0, 0.3);"},
    {"hfBlobby", "array x0[3], y0[3], z0[3], a0[3], b0[2]; x0[1] = 0; x0[2] = 1; x0[3] = x[1]; y0 = [0, 0.5, 1]; z0 = [0, -0.5, 1]; a0[1] = 1; a0[2] = 2; a0[3] = x[2]; b0 = [1.5, 1];\n my_model = hfBlobby(x, x0, y0, z0, a0, b0, 0.3);"},
    {"hfBlobby", "array x0[2], y0[3], z0[2], a0[2], b0[2]; x0 = [0, 1]; y0 = [0, 0.5, 1]; z0 = [0, -0.5]; a0[1] = x[3]; a0[2] = 2; b0 = [1.5, -1];\n my_model = hfBlobby(x, x0, y0, z0, a0, b0, x[2]);"},
    {"hfBlobby", "array x0[2], y0[2], z0[2], a0[2], b0[2]; x0 = [0, 1]; y0 = [0, 0.5]; z0 = [0, -0.5]; a0 = [200, 300]; b0 = [-1, -2];\n my_model = hfBlobby(x, x0, y0, z0, a0, b0, 0);"},
    {"hfMetaball", "array x0[1], y0[1], z0[1], b0[1], d0[1]; x0 = [0]; y0 = [0]; z0 = [0]; b0 = [-1]; d0 = [3];\n my_model = hfMetaball(x, x0, y0, z0, b0, d0, 0);", 2},
    {"hfStretch3D", "array y[3], o[3]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3] * 0; o = [0, 0, 0]; t = hfStretch3D(y, o, 0.5, 2, -2);\n my_model = atan2(y[3], -1) + y[1];"},
    {"hfMetaball", "array x0[3], y0[3], z0[3], b0[3], d0[3]; x0 = [0, 1, -1]; y0 = [0, 0.5, 0]; z0 = [0, -0.5, 0.5]; b0 = [1, 2, 1]; d0 = [1.5, 2, -1];\n my_model = hfMetaball(x, x0, y0, z0, b0, d0, 0.3);"},
    {"hfMetaball", "array x0[2], y0[2], z0[2], b0[2], d0[2]; x0 = [0, 1]; y0 = [0, 0.5]; z0 = [0, -0.5]; b0[1] = 1; b0[2] = x[1]; d0[1] = x[2] + 1; d0[2] = 2;\n my_model = hfMetaball(x, x0, y0, z0, b0, d0, 0.3);"},
    {"hfMetaball", "array x0[2], y0[1], z0[2], b0[2], d0[2]; x0 = [0, 1]; y0 = [0]; z0 = [0, -0.5]; b0 = [1, 1]; d0 = [1, 2];\n my_model = hfMetaball(x, x0, y0, z0, b0, d0, 0.3);"},
    {"hfSoft", "array x0[3], y0[3], z0[3], d0[3]; x0 = [0, 1, -1]; y0 = [0, 0.5, 0]; z0 = [0, -0.5, 0.5]; d0 = [1.5, 2, 1.2];\n my_model = hfSoft(x, x0, y0, z0, d0, 0.2);"},
    {"hfSoft", "array x0[2], y0[2], z0[2], d0[2]; x0 = [0, 1]; y0 = [0, 0.5]; z0 = [0, -0.5]; d0[1] = x[1] + 1; d0[2] = floor(x[2]) * 2;\n my_model = hfSoft(x, x0, y0, z0, d0, 0.2);"},
    {"hfSoft", "array x0[2], y0[2], z0[2], d0[2]; x0 = [0, 1]; y0 = [0, 0.5]; z0 = [0, -0.5]; d0 = [1, 0];\n my_model = hfSoft(x, x0, y0, z0, d0, 0.2);", 0.6},
    {"hfSoft", "array x0[2], y0[2], z0[2], d0[1]; x0 = [0, 1]; y0 = [0, 0.5]; z0 = [0, -0.5]; d0 = [1];\n my_model = hfSoft(x, x0, y0, z0, d0, 0.2);"},
    {"hfConvPoint", "array v[6], s0[2]; v[1] = 0; v[2] = 0; v[3] = 0; v[4] = 1; v[5] = 0.5; v[6] = x[3]; s0[1] = 1; s0[2] = 2 + x[1];\n my_model = hfConvPoint(x, v, s0, 0.4);"},
    {"hfConvPoint", "array v[6], s0[2]; v = [0, 0, 0, 1, 0.5, 0]; s0 = [1, 2];\n my_model = hfConvPoint(x, v, s0, 0.4);"},
    {"hfConvPoint", "array v[5], s0[2]; v = [0, 0, 0, 1, 0.5]; s0 = [1, 2];\n my_model = hfConvPoint(x, v, s0, 0.4);"},
    {"hfConvLine", "array b[6], e[6], s0[2]; b = [0, 0, 0, 1, 0.5, 0]; e = [1, 0, 0, 1, -0.5, 1]; s0 = [1, 2];\n my_model = hfConvLine(x, b, e, s0, 0.4);"},
    {"hfConvLine", "array b[6], e[6], s0[2]; b = [0, 0, 0, 1, 0.5, 0]; e[1] = floor(x[1]); e[2] = 0; e[3] = 0; e[4] = 1; e[5] = -0.5; e[6] = 1; s0[1] = 1; s0[2] = floor(x[2]);\n my_model = hfConvLine(x, b, e, s0, 0.4);"},
    {"hfConvLine", "array b[6], e[6], s0[2]; b = [0, 0, 0, 1, 0.5, 0]; e = [1, 0, 0, 1, -0.5, 1]; s0 = [1, 0];\n my_model = hfConvLine(x, b, e, s0, 0.4);", 2.5,
     "my_model(x[3], a[1])", true},
    {"hfConvLine", "array b[6], e[5], s0[2]; b = [0, 0, 0, 1, 0.5, 0]; e = [1, 0, 0, 1, -0.5]; s0 = [1, 2];\n my_model = hfConvLine(x, b, e, s0, 0.4);"},
    {"hfConvLineR", "array b[6], e[6]; b = [0, 0, 0, 1, 0.5, 0]; e = [1, 0, 0, 1, -0.5, 1];\n my_model = hfConvLineR(x, b, e, 0.4 + x[1]);"},
    {"hfConvLineR", "array b[6], e[6]; b = [0, 0, 0, 1, 0.5, 0]; e[1] = floor(x[1]); e[2] = 0; e[3] = 0; e[4] = 1; e[5] = -0.5; e[6] = 1;\n my_model = hfConvLineR(x, b, e, floor(x[3]) + 0.5);"},
    {"hfConvLineR", "array b[6], e[6]; b = [0, 0, 0, 0.2, 0.1, 0]; e = [0.3, 0, 0, 0.2, 0.1, 0.3];\n my_model = hfConvLineR(x, b, e, 2);", 1},
    {"hfConvLineR", "array b[3], e[7]; b = [0, 0, 0]; e = [1, 0, 0, 1, -0.5, 1, 1];\n my_model = hfConvLineR(x, b, e, 1);"},
    {"hfConvLineR", "array b[3], e[2]; b = [0, 0, 0]; e = [1, 0];\n my_model = hfConvLineR(x, b, e, 1);"},
    {"hfConvCurve", "array v[9], s0[2]; v = [0, 0, 0, 1, 0.5, 0, 1, -0.5, 1]; s0 = [1, 2];\n my_model = hfConvCurve(x, v, s0, 0.4);"},
    {"hfConvCurve", "array v[9], s0[2]; v[1] = 0; v[2] = 0; v[3] = 0; v[4] = floor(x[1]); v[5] = 0; v[6] = 0; v[7] = 1; v[8] = -0.5; v[9] = 1; s0[1] = 1; s0[2] = floor(x[2]);\n my_model = hfConvCurve(x, v, s0, 0.4);"},
    {"hfConvCurve", "array v[8], s0[2]; v = [0, 0, 0, 1, 0.5, 0, 1, -0.5]; s0 = [1, 2];\n my_model = hfConvCurve(x, v, s0, 0.4);"},
    {"hfConvCurve", "array v[9], s0[2]; v = [0, 0, 0, 1, 1, 1, 1, 1, 1]; s0 = [1, 2];\n my_model = hfConvCurve(x, v, s0, 0.4);", 2.5, "my_model(x[3], a[1])", true},
    {"hfNoiseG", "my_model = hfNoiseG(x, 0.7, 3.5, 0.4 * x[1]);"},
    {"hfNoiseG", "array y[2]; y[1] = x[1]; y[2] = x[2];\n my_model = hfNoiseG(y, 0.7, 3.5, 1);"},
    {"hfSawtooth", "my_model = hfSawtooth(x[1], 6, 1.5, 0.7 + 0.1 * x[2]) + hfSawtooth(x[2], 1, 1, 1);"},
    {"hfSawtooth", "my_model = hfSawtooth(x[1], 3.7, floor(x[3]), x[2]);"},
    {"hfDConeX", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfDConeX(x, c, 0.6);"},
    {"hfDConeY", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfDConeY(x, c, x[1]);"},
    {"hfDConeZ", "array c[3]; c[1] = 0.1; c[2] = x[3]; c[3] = 0.3;\n my_model = hfDConeZ(x, c, 0.6);"},
    {"hfDTorusX", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfDTorusX(x, c, 1.5, 0.5);"},
    {"hfDTorusY", "array c[3]; c = [0.1, 0.2, 0.3];\n my_model = hfDTorusY(x, c, x[1], 0.5);"},
    {"hfDTorusZ", "array c[2]; c = [0.1, 0.2];\n my_model = hfDTorusZ(x, c, 1.5, 0.5);"},
    {"hfDCylinder", "array c[3], u[3]; c = [0.1, 0.2, 0.3]; u = [1, 0.5, 0.2];\n my_model = hfDCylinder(x, c, u, 0.7);"},
    {"hfDCylinder", "array c[3], u[3]; c = [0.1, 0.2, 0.3]; u[1] = floor(x[1]); u[2] = 0; u[3] = floor(x[2]);\n my_model = hfDCylinder(x, c, u, 0.7);"},
    {"hfBlendUni", "my_model = hfBlendUni(x[1] - 0.2, 1 - x[2] * x[2], 0.5, 0.6, 0.7);"},
    {"hfBlendUni", "my_model = hfBlendUni(x[1], x[2], 0.5, floor(x[3]), 0.7);"},
    {"hfBlendInt", "my_model = hfBlendInt(x[1] - 0.2, 1 - x[2] * x[2], 0.5, 0.6, floor(x[3]));"},
    {"hfShift3D", "array y[3]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; t = hfShift3D(y, 0.5, x[1], -0.3);\n my_model = 1 - y[1] * y[1] - y[2] * y[2] - y[3] * y[3];"},
    {"hfShift3D", "array y[2]; y[1] = x[1]; y[2] = x[2]; r = hfShift3D(y, 0.5, 1, -0.3);\n my_model = r + y[1] + y[2];"},
    {"hfShift3D", "array y[4]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; y[4] = 7; r = hfShift3D(y, 0.5, 1, -0.3);\n my_model = r + y[1] + y[2] * y[3] - y[4];"},
    {"hfScale3D", "array y[3]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; t = hfScale3D(y, 0.5, floor(x[1]), 2);\n my_model = 1 - y[1] * y[1] - y[2] * y[2] - y[3] * y[3];"},
    {"hfRotate3DX", "array y[3]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; t = hfRotate3DX(y, 0.3 + x[1]);\n my_model = 1 - y[1] * y[1] - 2 * y[2] * y[2] - 3 * y[3] * y[3];"},
    {"hfRotate3DX", "array y[3]; y[1] = x[1]; y[2] = x[2] * 0; y[3] = 0; t = hfRotate3DX(y, 0.5);\n my_model = atan2(y[2], -1) + y[1];"},
    {"hfRotate3DY", "array y[3]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; t = hfRotate3DY(y, 0.7);\n my_model = 1 - y[1] * y[1] - 2 * y[2] * y[2] - 3 * y[3] * y[3];"},
    {"hfRotate3DZ", "array y[3]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; t = hfRotate3DZ(y, x[3]);\n my_model = 1 - y[1] * y[1] - 2 * y[2] * y[2] - 3 * y[3] * y[3];"},
    {"hfTwistX", "array y[3]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; t = hfTwistX(y, -1, 1, 0, 1.5);\n my_model = 1 - y[1] * y[1] - 2 * y[2] * y[2] - 3 * y[3] * y[3];"},
    {"hfTwistY", "array y[3]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; t = hfTwistY(y, floor(x[1]), 0, 0, 1.5);\n my_model = 1 - y[1] * y[1] - 2 * y[2] * y[2] - 3 * y[3] * y[3];"},
    {"hfTwistZ", "array y[3]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; t = hfTwistZ(y, -1, 2, x[1], 1.5);\n my_model = 1 - y[1] * y[1] - 2 * y[2] * y[2] - 3 * y[3] * y[3];"},
    {"hfStretch3D", "array y[3], o[3]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; o[1] = 0.1; o[2] = x[2]; o[3] = 0.3; t = hfStretch3D(y, o, 0.5, 2, floor(x[3]) + 0.5);\n my_model = 1 - y[1] * y[1] - 2 * y[2] * y[2] - 3 * y[3] * y[3];"},
    {"hfStretch3D", "array y[3], o[3]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; o[1] = 0.1; o[2] = x[2]; o[3] = 0.3; t = hfStretch3D(y, o, 0.5, floor(x[1]), 2);\n my_model = 1 - y[1] * y[1] - 2 * y[2] * y[2] - 3 * y[3] * y[3];"},
    {"hfTaperX", "array y[3]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; t = hfTaperX(y, -1, 1, 0.5, 1.5);\n my_model = 1 - y[1] * y[1] - 2 * y[2] * y[2] - 3 * y[3] * y[3];"},
    {"hfTaperY", "array y[3]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; t = hfTaperY(y, floor(x[1]), 0, 0.5, 0);\n my_model = 1 - y[1] * y[1] - 2 * y[2] * y[2] - 3 * y[3] * y[3];"},
    {"hfTaperZ", "array y[3]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; t = hfTaperZ(y, -1, 1, x[1], 1.5);\n my_model = 1 - y[1] * y[1] - 2 * y[2] * y[2] - 3 * y[3] * y[3];"},
    {"hfSpaceMapCubic", "array y[3], s0[6], t0[6], r0[6]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; s0 = [0, 0, 0, 1, 1, 0]; t0[1] = 0.5; t0[2] = 0.2; t0[3] = 0; t0[4] = 1; t0[5] = 1.5; t0[6] = x[1]; r0[1] = 1; r0[2] = 1; r0[3] = 1; r0[4] = 2; r0[5] = 2; r0[6] = floor(x[2]);\n t = hfSpaceMapCubic(y, s0, t0, r0);\n my_model = 1 - y[1] * y[1] - 2 * y[2] * y[2] - 3 * y[3] * y[3];"},
    {"hfSpaceMapCubic", "array y[3], s0[5], t0[6], r0[6]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; s0 = [0, 0, 0, 1, 1]; t0 = [0.5, 0.2, 0, 1, 1.5, 0]; r0 = [1, 1, 1, 2, 2, 2];\n r = hfSpaceMapCubic(y, s0, t0, r0);\n my_model = r + y[1];"},
    {"hfA_Step", "my_model = hfA_Step(x[1], 0.3) - 0.5 + x[2] * hfA_Step(x[3], x[2]);"},
    {"hfA_Pulse", "my_model = hfA_Pulse(x[1], 1, -0.5) - 0.5 + x[2] * hfA_Pulse(x[3], x[2], 0);"},
    {"hfA_Floor", "my_model = hfA_Floor(x[1] * 2) + x[2];"},
    {"hfA_SmoothStep", "my_model = hfA_SmoothStep(0, 0, 0, x[1], -1, 1.5) - 0.5 + hfA_SmoothStep(0, 0, 0, x[2], floor(x[3]), 1);"},
    {"hfA_Modulo", "my_model = hfA_Modulo(x[1] * 3, 1.5) - 0.7 + hfA_Modulo(x[2] * 5, floor(x[3]));"},
    {"hfA_SetColor", "f = 1 - x[1] * x[1] - x[2] * x[2];\n t = hfA_SetColor(f, s, 0.5, x[3], 0.25);\n my_model = f + t;", 2.5,
     "my_model(x[3], a[1], s[3])"},
    {"hfA_SetColor", "array c[2]; c = [0, 0]; f = 1 - x[1] * x[1] - x[2] * x[2];\n t = hfA_SetColor(f, c, 0.5, x[3], 0.25);\n my_model = f + t + c[1] + c[2];"},
    {"hfA_Lerp", "array o[3], c1[3], c2[2]; o = [9, 9, 9]; c1 = [1, 0.5, 0]; c2[1] = 0; c2[2] = x[3];\n t = hfA_Lerp(o, c1, c2, x[1], -1, 1);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3];"},
    {"hfA_Lerp", "array o[2], c1[3], c2[3]; o = [9, 9]; c1 = [1, 0.5, 0]; c2 = [0, 1, 2];\n t = hfA_Lerp(o, c1, c2, x[1], floor(x[2]), floor(x[3]));\n my_model = t + o[1] + 2 * o[2];"},
    {"hfA_Cerp", "array o[3], c1[3], c2[3]; o = [9, 9, 9]; c1 = [1, 0.5, 0]; c2[1] = 0; c2[2] = 1; c2[3] = x[2];\n t = hfA_Cerp(o, c1, c2, x[1], floor(x[3]), 1);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3];"},
    // hfA_Union (constant modes; a mode per point stays native)
    {"hfA_Union", "array o[3], c1[3], c2[3], ce[3]; o = [9, 8, 7]; c1 = [1, 0.5, 0]; c2[1] = 0; c2[2] = x[3]; c2[3] = 1; ce = [0, 0, 0];\n f1 = 1 - x[1] * x[1] - x[2] * x[2]; f2 = 0.5 - x[3] * x[3];\n t = hfA_Union(f1, f2, o, c1, c2, 0);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3];"},
    {"hfA_Union", "array o[3], c1[3], c2[2]; o = [9, 8, 7]; c1 = [1, 0.5, 0]; c2[1] = x[2]; c2[2] = 0.25;\n f1 = 1 - x[1] * x[1]; f2 = x[2];\n t = hfA_Union(f1, f2, o, c1, c2, 1);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3];"},
    {"hfA_Union", "array o[2], c1[3], c2[3]; o = [9, 8]; c1[1] = x[1]; c1[2] = 0.5; c1[3] = 2; c2 = [0, 1, 2];\n f1 = 0.8 - x[2] * x[2]; f2 = 0.8 - x[3] * x[3];\n t = hfA_Union(f1, f2, o, c1, c2, 2);\n my_model = t + o[1] + 2 * o[2];"},
    {"hfA_Union", "array o[3], c1[3], c2[3]; o = [9, 8, 7]; c1[1] = x[1] * 0; c1[2] = x[2]; c1[3] = 0; c2[1] = -(x[2] * 0); c2[2] = x[3]; c2[3] = -(x[3] * 0);\n f1 = 2 - x[1] * x[1]; f2 = 2 - x[2] * x[2];\n t = hfA_Union(f1, f2, o, c1, c2, 3);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3] + atan2(o[1], -1) + atan2(o[3], -1);"},
    {"hfA_Union", "array o[3], c1[3], c2[3]; o = [9, 8, 7]; c1[1] = x[1] * 0; c1[2] = x[2]; c1[3] = 0; c2[1] = -(x[2] * 0); c2[2] = x[3]; c2[3] = -(x[3] * 0);\n f1 = 2 - x[1] * x[1]; f2 = 2 - x[2] * x[2];\n t = hfA_Union(f1, f2, o, c1, c2, 4.2);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3] + atan2(o[1], -1) + atan2(o[3], -1);"},
    {"hfA_Union", "array o[3], c1[2], c2[3]; o = [9, 8, 7]; c1 = [1, 2]; c2[1] = x[1]; c2[2] = 3; c2[3] = 4;\n f1 = x[1]; f2 = x[2] - x[3];\n t = hfA_Union(f1, f2, o, c1, c2, 5);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3];"},
    {"hfA_Union", "array o[3], c1[3], c2[3]; o = [9, 8, 7]; c1 = [1, 2, 3]; c2 = [4, 5, 6];\n f1 = x[1]; f2 = x[2];\n t = hfA_Union(f1, f2, o, c1, c2, 2e7) + hfA_Union(f2, f1, o, c2, c1, 6);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3];"},
    {"hfA_Union", "array o[3], c1[3], c2[3]; o = [9, 8, 7]; c1 = [1, 2, 3]; c2 = [4, 5, 6];\n f1 = x[1]; f2 = x[2];\n t = hfA_Union(f1, f2, o, c1, c2, floor(x[3]));\n my_model = t + o[1] + 2 * o[2] + 3 * o[3];", 2.5, "my_model(x[3], a[1])", true},
    // the lookup tables and the spline (library/texture_tables.h)
    // the corpus's tables (attr_toolbox.hf: a[1] = 2, 3, 5), t below, between and above the entries
    {"hfA_LookUpTable", "array o[3], cm[9], en[3]; o = [0, 0, 0]; cm = [1, 0, 0, 0, 1, 0, 0, 0, 1]; en = [-5, 0, 5];\n t = hfA_LookUpTable(3 * x[2], o, cm, en);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3];"},
    {"hfA_SmoothLookUpTable", "array o[3], cm[9], en[3]; o = [0, 0, 0]; cm = [1, 0, 0, 0, 1, 0, 0, 0, 1]; en = [-5, 0, 5];\n t = hfA_SmoothLookUpTable(3 * x[2], o, cm, en);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3];"},
    {"hfA_Spline", "array o[3], k[12]; o = [0, 0, 0]; k = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1];\n t = hfA_Spline(o, k, 3 * x[3], -5, 5);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3];"},
    // entries and colours varying with x, unsorted, t exactly on entries (halves), fewer rows than entries
    {"hfA_LookUpTable", "array o[3], cm[9], en[5]; o = [9, 9, 9]; cm = [1, 0, 0, 0, 1, 0, 0, 0, 1]; cm[5] = x[1]; cm[9] = x[3]; en[1] = -1; en[2] = floor(2 * x[1]) * 0.5; en[3] = 0.5; en[4] = -0.5; en[5] = 1.5;\n t = hfA_LookUpTable(floor(2 * x[2]) * 0.5, o, cm, en);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3];"},
    {"hfA_SmoothLookUpTable", "array o[3], cm[9], en[5]; o = [9, 9, 9]; cm = [1, 0, 0, 0, 1, 0, 0, 0, 1]; cm[5] = x[1]; cm[9] = x[3]; en[1] = -1; en[2] = floor(2 * x[1]) * 0.5; en[3] = 0.5; en[4] = -0.5; en[5] = 1.5;\n t = hfA_SmoothLookUpTable(x[2], o, cm, en) + hfA_SmoothLookUpTable(floor(2 * x[3]) * 0.5, o, cm, en);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3];"},
    // dim 1, more rows than entries; a single entry; t NaN where exp overflows (out left alone)
    {"hfA_LookUpTable", "array o[1], cm[4], en[3], e1[1]; o = [7]; cm = [1, 2, 3, 4]; en = [-1, 0, 1];\n t = hfA_LookUpTable(x[1], o, cm, en) + hfA_LookUpTable(exp(900 * x[2]) - exp(900 * x[2]), o, cm, en);\n u = hfA_LookUpTable(x[3], o, cm, e1);\n my_model = t + u + o[1];"},
    {"hfA_SmoothLookUpTable", "array o[1], cm[4], en[3], e1[1]; o = [7]; cm = [1, 2, 3, 4]; en = [-1, 0, 1]; e1[1] = x[2];\n t = hfA_SmoothLookUpTable(x[1], o, cm, en) + hfA_SmoothLookUpTable(exp(900 * x[2]) - exp(900 * x[2]), o, cm, en);\n u = hfA_SmoothLookUpTable(x[3], o, cm, e1);\n my_model = t + u + o[1];"},
    // the sentinel: fewer colours than one row
    {"hfA_LookUpTable", "array o[3], cm[2], en[2]; o = [1, 2, 3]; cm = [1, 0]; en = [0, 1];\n t = hfA_LookUpTable(x[1], o, cm, en);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3];"},
    {"hfA_SmoothLookUpTable", "array o[3], cm[2], en[2]; o = [1, 2, 3]; cm = [1, 0]; en = [0, 1];\n t = hfA_SmoothLookUpTable(x[1], o, cm, en);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3];"},
    // 6 knot rows of dim 1 varying with x; vmax <= vmin; xs = 1, 2, 3 exactly (span ends); v NaN where exp overflows (out left alone)
    {"hfA_Spline", "array o[1], k[6]; o = [5]; k = [0, 1, -1, 2, 0.5, 3]; k[3] = x[1]; k[5] = x[2] * x[2];\n t = hfA_Spline(o, k, x[3], -2, 2);\n my_model = t + o[1];"},
    {"hfA_Spline", "array o[1], p[1], k[6]; o = [5]; k = [0.1, 0.7, -0.3, 0.9, 0.35, 0.13];\n t = hfA_Spline(o, k, floor(4 * x[3]) * 0.25, floor(x[1]), floor(x[2]));\n p = [5]; u = hfA_Spline(p, k, floor(2 * x[2]), -3, 0);\n my_model = t + u + o[1] + 2 * p[1];"},
    {"hfA_Spline", "array o[1], k[6]; o = [5]; k = [0, 1, -1, 2, 0.5, 3];\n t = hfA_Spline(o, k, exp(900 * x[3]) - exp(900 * x[3]), -2, 2) + hfA_Spline(o, k, x[2], -2, 2);\n my_model = t + o[1];"},
    // 6 knot rows of dim 3; too few rows (3 of dim 3, 3 of dim 1): the sentinel
    {"hfA_Spline", "array o[3], k[18]; o = [0, 0, 0]; k = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0, 0, 1, 1]; k[7] = x[1];\n t = hfA_Spline(o, k, 2 * x[3], -4, 4);\n my_model = t + o[1] + 2 * o[2] + 3 * o[3];"},
    {"hfA_Spline", "array o[3], k[11], p[1], q[3]; o = [1, 2, 3]; k = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0]; p = [4]; q = [0, 1, 2];\n t = hfA_Spline(o, k, x[3], -1, 1) + hfA_Spline(p, q, x[1], -1, 1);\n my_model = t + p[1] + o[1] + 2 * o[2] + 3 * o[3];"},
    // Clamp, Wave, Gradient, NoiseG, CheckerBoard, Wall
    {"hfA_Clamp", "my_model = hfA_Clamp(x[1], -1, 1) + 10 * hfA_Clamp(x[2], x[3], 0.5);"},
    {"hfA_Clamp", "my_model = hfA_Clamp(x[1], x[2], x[3]);"},  // lo > hi: hi wins
    {"hfA_Clamp", "my_model = hfA_Clamp(floor(x[1]), floor(x[2]), floor(x[3]));"},  // equal values
    {"hfA_Clamp", "my_model = hfA_Clamp(x[1] * 0, x[2] * 0, x[3] * 0);"},  // +0 and -0: which one wins shows
    {"hfA_Clamp", "my_model = hfA_Clamp(floor(x[1]) * 0, 0, floor(x[2]) * 0) + hfA_Clamp(x[3], 0, 0);"},
    {"hfA_Wave", "my_model = hfA_Wave(x[2], 0.1, 0.9, 2) + hfA_Wave(x[1], 0, 360, 0.5);"},
    {"hfA_Wave", "my_model = hfA_Wave(x[1], x[2], x[3], 3) + hfA_Wave(x[1], 0.9, 0.1, x[3]);"},  // c1 > c2
    {"hfA_Wave", "my_model = hfA_Wave(x[1], x[2] * 0, x[3] * 0, 2);"},
    {"hfA_Wave", "my_model = hfA_Wave(x[1], floor(x[2]) * 0, floor(x[3]), 0) + hfA_Wave(x[1], floor(x[2]), floor(x[3]), x[3]);"},
    {"hfA_Gradient", "my_model = hfA_Gradient(x[1], 0.2, 0.8, -1, 1);"},
    {"hfA_Gradient", "my_model = hfA_Gradient(x[1], x[2], x[3], floor(x[2]), floor(x[3]));"},  // vmin >= vmax
    {"hfA_Gradient", "my_model = hfA_Gradient(x[1] * 0, x[2] * 0, x[3] * 0, 0, 1) + hfA_Gradient(x[1], 1, 0, 0.5, 0.5);"},
    {"hfA_Gradient", "my_model = hfA_Gradient(floor(x[1]) * 0, x[2] * 0, floor(x[3]), 0, floor(x[3]));"},
    {"hfA_NoiseG", "my_model = hfA_NoiseG(x, 0.7, 1.4) + hfA_NoiseG(x, 1.4, 0.7);"},
    {"hfA_NoiseG", "my_model = hfA_NoiseG(x, 2 + x[1], 0.4 * x[2]);"},
    {"hfA_NoiseG", "array y[4]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; y[4] = 7;\n my_model = hfA_NoiseG(y, 3, 1);"},
    {"hfA_NoiseG", "array y[2]; y[1] = x[1]; y[2] = x[2];\n my_model = hfA_NoiseG(y, 3, 1);"},
    {"hfA_CheckerBoard", "array out[3], c1[3], c2[3], blk[3], gap[3]; out = [0, 0, 0]; c1 = [1, 0, 0]; c2 = [0, 0, 1]; blk = [1, 1, 1]; gap = [0.5, 0.5, 0.5];\n e = hfA_CheckerBoard(x, blk, gap, out, c1, c2);\n my_model = e + out[1] + 2 * out[2] + 3 * out[3];", 6},
    {"hfA_CheckerBoard", "array out[2], c1[3], c2[3], blk[3], gap[3]; out = [9, 9]; c1[1] = x[3]; c1[2] = 0.5; c1[3] = 2; c2 = [0, 1, 2]; blk[1] = x[1]; blk[2] = 0.7; blk[3] = floor(x[3]); gap[1] = 0.5; gap[2] = x[2]; gap[3] = 0;\n e = hfA_CheckerBoard(x, blk, gap, out, c1, c2);\n my_model = e + out[1] + 2 * out[2];"},
    {"hfA_CheckerBoard", "array out[4], c1[3], c2[3], blk[3], gap[4]; out = [9, 9, 9, 9]; c1 = [1, 0.5, 0]; c2 = [0, 1, 2]; blk = [0.3, 0.4, 0.5]; gap = [0.2, 0, 0.1, 5];\n e = hfA_CheckerBoard(x, blk, gap, out, c1, c2);\n my_model = e + out[1] + 2 * out[2] + 3 * out[3] + 4 * out[4];"},
    {"hfA_CheckerBoard", "array out[3], c1[3], c2[2], blk[3], gap[3]; out = [9, 9, 9]; c1 = [1, 0.5, 0]; c2 = [0, 1]; blk = [1, 1, 1]; gap = [1, 1, 1];\n e = hfA_CheckerBoard(x, blk, gap, out, c1, c2);\n my_model = e + out[1] + 2 * out[2] + 3 * out[3];"},  // colour sizes differ: 1, out untouched
    {"hfA_CheckerBoard", "array out[3], c1[3], c2[3], blk[2], gap[3]; out = [9, 9, 9]; c1 = [1, 0.5, 0]; c2 = [0, 1, 2]; blk = [1, 1]; gap = [1, 1, 1];\n e = hfA_CheckerBoard(x, blk, gap, out, c1, c2);\n my_model = e + out[1];"},  // sentinel
    {"hfA_CheckerBoard", "array out[3], c1[3], c2[3], blk[3], gap[3]; out = [9, 9, 9]; c1 = [1, 0.5, 0]; c2 = [0, 1, 2]; blk = [1, -1, 1]; gap = [1, 1, 1];\n e = hfA_CheckerBoard(x, blk, gap, out, c1, c2);\n my_model = e + out[1];"},  // period 0: sentinel
    {"hfA_Wall", "array out[3], c1[3], c2[3], br[3], sp[3]; out = [0, 0, 0]; c1 = [0.8, 0.3, 0.2]; c2 = [0.6, 0.6, 0.6]; br = [0.8, 0.3, 0.4]; sp = [0.05, 0.05, 0.05];\n e = hfA_Wall(x, br, sp, out, c1, c2);\n my_model = e + out[1] + 2 * out[2] + 3 * out[3];", 6},
    {"hfA_Wall", "array out[3], c1[2], c2[4], br[4], sp[3]; out = [9, 9, 9]; c1 = [1, 0.5]; c2[1] = 0; c2[2] = 1; c2[3] = x[3]; c2[4] = 3; br[1] = 0.5 + x[1]; br[2] = 0.3; br[3] = floor(x[3]) * 0.5; br[4] = x[2]; sp[1] = x[2] * 0.1; sp[2] = -0.1; sp[3] = 0.05;\n e = hfA_Wall(x, br, sp, out, c1, c2);\n my_model = e + out[1] + 2 * out[2] + 3 * out[3];"},
    {"hfA_Wall", "array out[2], c1[3], c2[3], br[4], sp[3]; out = [9, 9]; c1 = [1, 0.5, 0]; c2 = [0, 1, 2]; br = [0.25, 0.1, 0.2, 0]; sp = [0, 0.02, 0];\n e = hfA_Wall(x, br, sp, out, c1, c2);\n my_model = e + out[1] + 2 * out[2];", 40},
    {"hfA_Wall", "array out[3], c1[3], c2[3], br[3], sp[2]; out = [9, 9, 9]; c1 = [1, 0.5, 0]; c2 = [0, 1, 2]; br = [1, 1, 1]; sp = [1, 1];\n e = hfA_Wall(x, br, sp, out, c1, c2);\n my_model = e + out[1];"},  // sentinel
    {"hfA_Wall", "array out[3], c1[3], c2[3], br[3], sp[3]; out = [9, 9, 9]; c1 = [1, 0.5, 0]; c2 = [0, 1, 2]; br = [1, 0, 1]; sp = [1, -1, 1];\n e = hfA_Wall(x, br, sp, out, c1, c2);\n my_model = e + out[1];"},  // period 0: sentinel
    {"hfSpaceMapExp", "array y[3], s0[3], t0[3], r0[3]; y[1] = x[1]; y[2] = x[2]; y[3] = x[3]; s0 = [0, 0, 0]; t0[1] = 0.5; t0[2] = 0.2; t0[3] = x[3]; r0 = [1, 0.5, 1];\n t = hfSpaceMapExp(y, s0, t0, r0);\n my_model = 1 - y[1] * y[1] - 2 * y[2] * y[2] - 3 * y[3] * y[3];"},
};

// Scalar (native) vs scalar (lowered) at every point: the same success, message, location,
// and bitwise the same value.
void compare_points(const Tape& native, const Tape& lowered, const std::vector<std::vector<double>>& pts,
                    const std::string& what, int& errors_seen) {
  ScalarEvaluator en(std::make_shared<Tape>(native)), el(std::make_shared<Tape>(lowered));
  ASSERT_EQ(native.s_dim, lowered.s_dim);
  for (const auto& p : pts) {
    double fn = 0, fl = 0;
    std::vector<double> sn(native.s_dim), sl(native.s_dim);
    RuntimeError rn, rl;
    const bool okn = en.eval(p.data(), nullptr, &fn, sn.data(), &rn);
    const bool okl = el.eval(p.data(), nullptr, &fl, sl.data(), &rl);
    ASSERT_EQ(okn, okl) << what << " at (" << p[0] << ", " << p[1] << ", " << p[2] << "): " << rn.message << " / "
                        << rl.message;
    if (!okn) {
      ++errors_seen;
      EXPECT_EQ(rn.message, rl.message) << what;
      EXPECT_EQ(rn.loc.line, rl.loc.line) << what;
      EXPECT_EQ(rn.loc.col, rl.loc.col) << what;
      continue;
    }
    EXPECT_EQ(fn, fl) << what << " at (" << p[0] << ", " << p[1] << ", " << p[2] << ")";
    EXPECT_EQ(std::signbit(fn), std::signbit(fl)) << what << " at (" << p[0] << ", " << p[1] << ", " << p[2] << ")";
    for (size_t i = 0; i < sn.size(); ++i) EXPECT_EQ(sn[i], sl[i]) << what << " s[" << i + 1 << "]";
  }
}

// The batch evaluator (double) gives the scalar values and errors on the lowered tape.
void compare_batch(const std::shared_ptr<const Tape>& tape, const std::vector<std::vector<double>>& pts,
                   const std::string& what) {
  const size_t n = pts.size();
  std::vector<std::vector<double>> xs(3, std::vector<double>(n));
  for (size_t p = 0; p < n; ++p)
    for (int i = 0; i < 3; ++i) xs[i][p] = pts[p][i];
  const double* xp[3] = {xs[0].data(), xs[1].data(), xs[2].data()};
  std::vector<double> f(n);
  std::vector<int32_t> err(n);
  std::vector<const char*> msg(n);
  BatchEvaluator<double> batch(tape);
  batch.eval(n, xp, nullptr, f.data(), nullptr, err.data(), msg.data());
  ScalarEvaluator scalar(tape);
  for (size_t p = 0; p < n; ++p) {
    double fs;
    RuntimeError e;
    const bool ok = scalar.eval(pts[p].data(), nullptr, &fs, nullptr, &e);
    ASSERT_EQ(ok, err[p] == kBatchOk) << what << " batch, point " << p << ": " << e.message;
    if (ok) EXPECT_EQ(fs, f[p]) << what << " batch, point " << p;
    else EXPECT_EQ(e.message, msg[p]) << what << " batch";
  }
}

// Interval containment over small boxes, and the pruned tape gives the same values.
void check_intervals(const std::shared_ptr<const Tape>& tape, std::mt19937& rng, double box, const std::string& what) {
  std::uniform_real_distribution<double> u(-box, box), w(0.01, 0.5), t(0, 1);
  IntervalEvaluator iv(tape);
  ScalarEvaluator scalar(tape);
  for (int b = 0; b < 20; ++b) {
    Interval x[3];
    for (auto& xi : x) {
      const double lo = u(rng);
      xi = {lo, lo + w(rng)};
    }
    bool may_fail = false;
    const Interval F = iv.eval(x, nullptr, &may_fail);
    auto pruned = iv.prune();
    ScalarEvaluator ps(pruned);
    for (int k = 0; k < 10; ++k) {
      double p[3], f, fp;
      for (int i = 0; i < 3; ++i) p[i] = x[i].lo + t(rng) * (x[i].hi - x[i].lo);
      RuntimeError e;
      const bool ok = scalar.eval(p, nullptr, &f, nullptr, &e);
      if (!ok) {
        EXPECT_TRUE(may_fail) << what << ": " << e.message;
        continue;
      }
      EXPECT_TRUE(F.contains(f)) << what << ": " << f << " not in [" << F.lo << ", " << F.hi << "]";
      ASSERT_TRUE(ps.eval(p, nullptr, &fp, nullptr, &e)) << what << " pruned: " << e.message;
      EXPECT_EQ(f, fp) << what << " pruned";
    }
  }
}

TEST(Lower, EveryExpansionAgreesWithItsKernel) {
  std::mt19937 rng(12345);
  std::set<std::string> covered;
  int errors = 0;  // points where both raised the same error
  for (const Case& c : kCases) {
    const std::string text = model(c), what = std::string(c.fn) + ": " + c.body;
    const int fn = lib::find(c.fn);
    ASSERT_GE(fn, 0) << c.fn;
    CompileOptions on, off;
    off.lower = false;
    Compiled lowered = compile_text(text, on), native = compile_text(text, off);
    ASSERT_TRUE(lowered.tape) << what << "\n" << lowered.messages;
    ASSERT_TRUE(native.tape) << what << "\n" << native.messages;
    EXPECT_EQ(calls_of(*lowered.tape, fn), c.stays_native ? 1 : 0) << what << "\n" << disassemble(*lowered.tape);
    std::uniform_real_distribution<double> u(-c.box, c.box);
    std::vector<std::vector<double>> pts(200, std::vector<double>(3));
    for (auto& p : pts)
      for (double& v : p) v = u(rng);
    pts.push_back({0, 0, 0});  // centres: 0/0 cases of the kernels
    pts.push_back({0.1, 0.2, 0.3});
    pts.push_back({1, 0.5, -0.5});
    pts.push_back({1, 0, 0});
    compare_points(*native.tape, *lowered.tape, pts, what, errors);
    compare_batch(lowered.tape, pts, what);
    check_intervals(lowered.tape, rng, c.box, what);
    covered.insert(c.fn);
  }
  EXPECT_GE(covered.size(), 55u);
  EXPECT_GT(errors, 500);  // the error paths were reached
}

// NaN and infinite arguments (n = inf - inf, q = +-inf for x[1] != 0), which the interval
// check above cannot take: fmin/fmax give the other operand for one NaN, and a NaN result is
// the texturing error, in both forms and in the batch evaluator.
TEST(Lower, TextureFunctionsTakeNaNAsTheirKernels) {
  const char* kBodies[][3] = {  // function, arrays, statements
      {"hfA_Clamp", "", "my_model = hfA_Clamp(n, x[2], x[3]) + hfA_Clamp(x[1], n, x[3]) + hfA_Clamp(x[1], x[2], n);"},
      {"hfA_Clamp", "", "my_model = hfA_Clamp(q, -q, x[3]) + hfA_Clamp(x[1], q, -q) + hfA_Clamp(n, n, x[3]);"},
      {"hfA_Clamp", "", "my_model = hfA_Clamp(n, n, n);"},  // NaN: the error
      {"hfA_Wave", "", "my_model = hfA_Wave(x[1], n, x[3], 2) + hfA_Wave(x[1], x[2], n, 2) + hfA_Wave(x[1], q, x[2], 2);"},
      {"hfA_Wave", "", "my_model = hfA_Wave(q, 0.1, 0.9, 2);"},
      {"hfA_Gradient", "", "my_model = hfA_Gradient(x[1], 0, 1, n, 1) + hfA_Gradient(q, x[2], x[3], -1, 1);"},
      {"hfA_NoiseG", "array y[3];", "y[1] = x[1]; y[2] = q; y[3] = x[3];\n my_model = hfA_NoiseG(y, 1, 1) + hfA_NoiseG(x, 1, n);"},
      {"hfA_CheckerBoard", "array out[3], c1[3], c2[3], blk[3], gap[3];", "out = [0, 0, 0]; c1 = [1, 0, 0]; c2[1] = n; c2[2] = 0; c2[3] = 1; blk = [1, 1, 1]; gap[1] = 0.5; gap[2] = q; gap[3] = 0.5;\n e = hfA_CheckerBoard(x, blk, gap, out, c1, c2);\n my_model = e + out[1];"},
      {"hfA_Wall", "array out[3], c1[3], c2[3], br[3], sp[3], y[3];", "y[1] = x[1]; y[2] = q; y[3] = x[3]; out = [0, 0, 0]; c1 = [1, 0, 0]; c2 = [0, 0, 1]; br[1] = n; br[2] = 0.3; br[3] = 0.4; sp = [0.05, 0.05, 0.05];\n e = hfA_Wall(y, br, sp, out, c1, c2);\n my_model = e + out[1];"},
  };
  std::mt19937 rng(777);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  int errors = 0;
  for (const auto& [fn, arrays, body] : kBodies) {
    const std::string text =
        std::string("my_model(x[3], a[1])\n{\n ") + arrays + "\n q = x[1] * 1e300 * 1e300; n = q - q;\n " + body + "\n}\n";
    CompileOptions on, off;
    off.lower = false;
    Compiled lowered = compile_text(text, on), native = compile_text(text, off);
    ASSERT_TRUE(lowered.tape && native.tape) << body << "\n" << lowered.messages << native.messages;
    EXPECT_EQ(calls_of(*lowered.tape, lib::find(fn)), 0) << body;
    std::vector<std::vector<double>> pts(50, std::vector<double>(3));
    for (auto& p : pts)
      for (double& v : p) v = u(rng);
    pts.push_back({0, 0, 0});
    pts.push_back({0, 1, -1});
    compare_points(*native.tape, *lowered.tape, pts, body, errors);
    compare_batch(lowered.tape, pts, body);
  }
  EXPECT_GT(errors, 50);  // the NaN results were reached
}

int count_op(const Tape& t, Op op) {
  int n = 0;
  for (const Instr& in : t.code) n += in.op == op;
  return n;
}

int count_checks(const Tape& t) {
  int n = 0;
  for (const Instr& in : t.code) n += is_check(in.op);
  return n;
}

// The expansions' `le(abs(v), inf) and le(abs(w), DBL_MAX) and ...` checks are emitted as one
// AssertNotNaN / AssertFinite per value (no abs, le or and left), with the same outcome: the
// message and location of the call at a NaN or an overflowing point, in every evaluator.
TEST(Lower, NaNAndOverflowChecksAreFused) {
  const char* text =
      "my_model(x[3], a[1])\n{\n array c[3], v[3];\n c = [0, 0, 0]; v = [-6, -6, -6];\n"
      " my_model = hfBlock(x, v, 12, 12, 12) \\ hfSphere(x, c, 7);\n}\n";
  Compiled m = compile_text(text);
  ASSERT_TRUE(m.tape) << m.messages;
  EXPECT_EQ(count_op(*m.tape, Op::Assert), 0) << disassemble(*m.tape);
  EXPECT_EQ(count_op(*m.tape, Op::Abs), 0) << disassemble(*m.tape);
  EXPECT_EQ(count_op(*m.tape, Op::And), 0) << disassemble(*m.tape);
  EXPECT_EQ(count_op(*m.tape, Op::AssertNotNaN), 2) << disassemble(*m.tape);
  EXPECT_EQ(count_op(*m.tape, Op::AssertFinite), 4) << disassemble(*m.tape);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  // Inside, outside, overflowing ((6 - x)(x + 6) = -inf at 1e200), NaN, infinite.
  const std::vector<std::vector<double>> pts = {{1, 2, 3}, {9, 0, 0}, {1e200, 1, 1}, {nan, 0, 0}, {inf, 0, 0}, {-inf, 1e300, 0}};
  const bool expect_ok[] = {true, true, false, false, false, false};
  for (size_t p = 0; p < pts.size(); ++p) {
    Point r = eval_at(*m.tape, pts[p]);
    EXPECT_EQ(r.ok, expect_ok[p]) << "point " << p;
    if (!r.ok) {
      EXPECT_EQ(r.error.message, "library function: the result is not a number for these arguments");
    }
  }
  compare_batch(m.tape, pts, "fused checks");
}

// A texturing expansion's NaN check goes with its outputs, as a native call's errors go with
// the call: an unused hfA_Wave leaves nothing behind, a used one keeps its check, and the
// tape of F alone drops the checks of calls that only feed s[] (with what they read).
TEST(Lower, TextureChecksGoWithTheirOutputs) {
  const std::string head = "my_model(x[3], a[1], s[3])\n{\n array o[3], c1[3], c2[3], b[3], g[3];\n";
  Compiled dead = compile_text(head + " w = hfA_Wave(x[1], 0.2, 0.8, 3);\n my_model = 1 - x[2];\n}\n");
  ASSERT_TRUE(dead.tape) << dead.messages;
  EXPECT_EQ(count_checks(*dead.tape), 0) << disassemble(*dead.tape);
  EXPECT_EQ(count_op(*dead.tape, Op::Sin), 0) << disassemble(*dead.tape);
  Compiled used = compile_text(head + " w = hfA_Wave(x[1], 0.2, 0.8, 3);\n my_model = w - x[2];\n}\n");
  ASSERT_TRUE(used.tape) << used.messages;
  EXPECT_EQ(count_checks(*used.tape), 1) << disassemble(*used.tape);
  EXPECT_FALSE(eval_at(*used.tape, {std::numeric_limits<double>::infinity(), 0, 0}).ok);  // sin(inf): the NaN error

  Compiled wall = compile_text(head +
                               " o = [0, 0, 0]; c1 = [1, 0, 0]; c2[1] = hfA_NoiseP(x); c2[2] = 0; c2[3] = x[3];"
                               " b = [0.8, 0.3, 0.4]; g = [0.05, 0.05, 0.05];\n"
                               " t = hfA_Wall(x, b, g, o, c1, c2);\n s[1] = o[1]; s[2] = o[2]; s[3] = o[3];\n"
                               " my_model = 1 - x[1] * x[1] - x[2] * x[2];\n}\n");
  ASSERT_TRUE(wall.tape) << wall.messages;
  EXPECT_GT(count_checks(*wall.tape), 0);
  auto geo = geometry_tape(wall.tape);
  EXPECT_EQ(count_checks(*geo), 0) << disassemble(*geo);
  EXPECT_EQ(count_op(*geo, Op::Call), 0) << disassemble(*geo);  // NoiseP fed only the Wall's colours
}

// A certain error (constant arguments) stays a native call, which reports it at runtime.
TEST(Lower, ConstantErrorsStayNative) {
  const char* text = "my_model(x[3], a[1])\n{\n array c[3]; c = [0, 0, 0];\n my_model = hfConeX(x, c, 0);\n}\n";
  Compiled lowered = compile_text(text);
  ASSERT_TRUE(lowered.tape) << lowered.messages;
  EXPECT_EQ(calls_of(*lowered.tape, lib::find("hfConeX")), 1);
  Point p = eval_at(*lowered.tape, {1, 2, 3});
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.error.message, "hfConeX: R is zero");
}

// Lookup tables and splines are expanded up to a size (library/texture_tables.h); larger ones stay
// native calls. A table of n entries has n - 1 intervals (at most 64); a spline of nk knot
// rows nk - 3 spans (at most 64 elements: spans x size(out)).
TEST(Lower, LargeTablesStayNative) {
  auto table = [](const char* fn, int n) {
    std::string en = "[", cm = "[";
    for (int i = 0; i < n; ++i) {
      en += (i ? ", " : "") + std::to_string(0.1 * i - 3);
      cm += (i ? ", " : "") + std::to_string(0.01 * i);
    }
    return std::string("my_model(x[3], a[1])\n{\n array o[1], cm[") + std::to_string(n) + "], en[" +
           std::to_string(n) + "]; o = [0];\n cm = " + cm + "];\n en = " + en + "];\n t = " + fn +
           "(x[1], o, cm, en);\n my_model = t + o[1];\n}\n";
  };
  for (const char* fn : {"hfA_LookUpTable", "hfA_SmoothLookUpTable"}) {
    Compiled at = compile_text(table(fn, 65)), over = compile_text(table(fn, 66));
    ASSERT_TRUE(at.tape && over.tape) << at.messages << over.messages;
    EXPECT_EQ(calls_of(*at.tape, lib::find(fn)), 0) << fn;
    EXPECT_EQ(calls_of(*over.tape, lib::find(fn)), 1) << fn;
    // Lowered or not, the values agree with the other path at a point in the table.
    CompileOptions off;
    off.lower = false;
    Compiled native = compile_text(table(fn, 65), off);
    EXPECT_EQ(eval_at(*at.tape, {0.37, 0, 0}).f, eval_at(*native.tape, {0.37, 0, 0}).f) << fn;
  }
  auto spline = [](int rows, int dim) {
    std::string k = "[";
    for (int i = 0; i < rows * dim; ++i) k += (i ? ", " : "") + std::to_string(0.03 * i);
    return "my_model(x[3], a[1])\n{\n array o[" + std::to_string(dim) + "], k[" + std::to_string(rows * dim) +
           "];\n k = " + k + "];\n t = hfA_Spline(o, k, x[1], -1, 1);\n my_model = t + o[1];\n}\n";
  };
  const int fn = lib::find("hfA_Spline");
  Compiled at = compile_text(spline(67, 1)), over = compile_text(spline(68, 1)), wide = compile_text(spline(25, 3));
  ASSERT_TRUE(at.tape && over.tape && wide.tape);
  EXPECT_EQ(calls_of(*at.tape, fn), 0);
  EXPECT_EQ(calls_of(*over.tape, fn), 1);
  EXPECT_EQ(calls_of(*wide.tape, fn), 1);  // 22 spans of 3 elements
}

// hfSphere is a handful of ops, and an unlowered model keeps its Call.
TEST(Lower, SphereIsShort) {
  const char* text = "my_model(x[3], a[1])\n{\n array c[3]; c = [1, 2, 3];\n my_model = hfSphere(x, c, 2);\n}\n";
  Compiled lowered = compile_text(text);
  ASSERT_TRUE(lowered.tape);
  EXPECT_LE(lowered.tape->size(), 12u) << disassemble(*lowered.tape);
  CompileOptions off;
  off.lower = false;
  Compiled native = compile_text(text, off);
  EXPECT_EQ(calls_of(*native.tape, lib::find("hfSphere")), 1);
}

}  // namespace
