// Gardner's sine series for hfA_NoiseG (texture_noise.cpp); hfNoiseG, hfSawtooth and the
// series itself are written once over the value type in frep_primitives.h.
#include "frep_primitives.h"
#include "kernels.h"

namespace hfx::lib::kern {

double gardner_series(const double* x, double a1, double freq, double phase) {
  return gen::gardner_series(x[0], x[1], x[2], a1, freq, phase);
}

}  // namespace hfx::lib::kern
