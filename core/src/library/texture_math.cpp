// The scalar helpers of the texturing library (clamp, step, pulse, smoothstep, modulo,
// floor) as native kernels and their batched forms.
#include <cmath>

#include "lanes.h"
#include "texture.h"
#include "texture_math.h"

namespace hfx::lib::tex {

// Written once over the value type in texture_math.h (the compiler expands the same text).
double clamp(Arg* a, Status& s) { return gen::native<gen::clamp>(a, s); }
double step(Arg* a, Status& s) { return gen::native<gen::step>(a, s); }
double pulse(Arg* a, Status& s) { return gen::native<gen::pulse>(a, s); }
double smooth_step(Arg* a, Status& s) { return gen::native<gen::smooth_step>(a, s); }
double modulo(Arg* a, Status& s) { return gen::native<gen::modulo>(a, s); }
double floor_trunc(Arg* a, Status& s) { return gen::native<gen::floor_trunc>(a, s); }

// The batched forms (lanes.h): the kernels above inlined into a loop over the lanes.
HFX_LANES_KERNEL(clamp, Guard::Texture)
HFX_LANES_KERNEL(step, Guard::Texture)
HFX_LANES_KERNEL(pulse, Guard::Texture)
HFX_LANES_KERNEL(smooth_step, Guard::Texture)
HFX_LANES_KERNEL(modulo, Guard::Texture)
HFX_LANES_KERNEL(floor_trunc, Guard::Texture)

}  // namespace hfx::lib::tex
