// The JIT's float vector math: vec_math.h's sin, cos, exp, atan and pow, instruction for
// instruction, each half of a vector widened to 8 doubles and the halves' chains interleaved.
#include "batch_jit_generator.h"

#ifdef HFX_JIT
namespace hfx::jit::detail {

// The end of sincos_f: the value (member v of each half) negated in quadrants 2 and 3
// (bit 1 of the quadrant, member q, moved to the sign), both halves rounded to float and
// joined, stored to dst's register. Clobbers q, zmm14 and zmm15.
template <class T>
void Generator<T>::store_sincos(Zmm Half::*q, Zmm Half::*v, int dst) {
  for (int i = 0; i < 2; ++i) vpandq(halves[i].*q, halves[i].*q, i64(2));
  for (int i = 0; i < 2; ++i) vpsllq(halves[i].*q, halves[i].*q, 62);
  for (int i = 0; i < 2; ++i) vpxorq(halves[i].*v, halves[i].*v, halves[i].*q);
  store_halves(v, dst);
}

// Each half of the 16 floats of A widened to 8 doubles, into x (A is free afterwards).
template <class T>
void Generator<T>::widen(const Zmm& A) {
  vcvtps2pd(zmm0, Xbyak::Ymm(A.getIdx()));
  vextractf32x8(ymm7, A, 1);
  vcvtps2pd(zmm7, ymm7);
}

template <class T>
void Generator<T>::reduce(double inv, double c1, double c2, double c3, std::span<Half> hs) {
  each(hs, [&](Half& h) { vmulpd(h.k, h.x, d64(inv)); });
  each(hs, [&](Half& h) { vaddpd(h.k, h.k, d64(batch_jit_math::vm::kRound)); });
  each(hs, [&](Half& h) { vsubpd(h.n, h.k, d64(batch_jit_math::vm::kRound)); });
  each(hs, [&](Half& h) { vmulpd(h.r, h.n, d64(c1)); });
  each(hs, [&](Half& h) { vsubpd(h.r, h.x, h.r); });
  each(hs, [&](Half& h) { vmulpd(h.x, h.n, d64(c2)); });
  each(hs, [&](Half& h) { vsubpd(h.r, h.r, h.x); });
  each(hs, [&](Half& h) { vmulpd(h.x, h.n, d64(c3)); });
  each(hs, [&](Half& h) { vsubpd(h.r, h.r, h.x); });
}

// Member v of both halves rounded to float, joined and stored to dst's register.
template <class T>
void Generator<T>::store_halves(Zmm Half::*v, int dst) {
  vcvtpd2ps(ymm14, halves[0].*v);
  vcvtpd2ps(ymm15, halves[1].*v);
  vinsertf32x8(zmm15, zmm14, ymm15, 1);
  store(dst, 15);
}

// vm::exp_d on x of both halves, into p.
template <class T>
void Generator<T>::exp_d() {
  namespace vm = batch_jit_math::vm;
  reduce(vm::kLog2e, vm::kLn2a, vm::kLn2b, vm::kLn2c);
  both([&](Half& h) { vbroadcastsd(h.p, m64(vm::kExpCoeffs[0])); });
  for (size_t i = 1; i < std::size(vm::kExpCoeffs); ++i) {
    both([&](Half& h) { vmulpd(h.p, h.p, h.r); });
    both([&](Half& h) { vaddpd(h.p, h.p, d64(vm::kExpCoeffs[i])); });
  }
  both([&](Half& h) { vpaddq(h.k, h.k, i64(1023)); });  // 2^n: (bits(k) + 1023) << 52
  both([&](Half& h) { vpsllq(h.k, h.k, 52); });
  both([&](Half& h) { vmulpd(h.p, h.p, h.k); });
}

// vm::exp_f on 16 floats of A (clobbered): the argument clamped to +-200 as the float
// selects do (NaN stays), each half widened to 8 doubles for exp_d (Cody-Waite reduction,
// degree-9 Horner, 2^n from the integer bits), the halves interleaved; stored to dst's
// register. Uses zmm0-15 and k1.
template <class T>
void Generator<T>::exp_f(const Zmm& A, int dst) {
  vcmpps(k1, A, f32(-200.0f), kLtOQ);
  vbroadcastss(A | k1, ptr[rip + pooled(std::bit_cast<uint32_t>(-200.0f), 4)]);
  vcmpps(k1, A, f32(200.0f), kGtOQ);
  vbroadcastss(A | k1, ptr[rip + pooled(std::bit_cast<uint32_t>(200.0f), 4)]);
  widen(A);
  exp_d();
  store_halves(&Half::p, dst);
}

// vm::atan_f on 16 floats of A (register a; clobbered): |A| clamped to 1e30 and the case
// decided in float (t <= tan(pi/8), <= tan(3pi/8), beyond), each half widened for
// atan_pos's 0/1 factors, one division and atan_poly's Horner, the sign of A put back;
// stored to dst's register. Uses zmm0-15 and k1-k5.
template <class T>
void Generator<T>::atan_f(const Zmm& A, int a, int dst) {
  namespace vm = batch_jit_math::vm;
  vpandd(A, A, cst(abs_));
  vcmpps(k1, A, f32(1e30f), kGtOQ);
  vbroadcastss(A | k1, ptr[rip + pooled(std::bit_cast<uint32_t>(1e30f), 4)]);
  vcmpps(k2, A, f32(0.41421356f), kGtOQ);  // mid, halves[0].odd (low 8 lanes)
  vcmpps(k3, A, f32(2.41421356f), kGtOQ);  // high, halves[0].even
  kshiftrw(k4, k2, 8);                      // the upper 8 lanes': halves[1]
  kshiftrw(k5, k3, 8);
  widen(A);  // t in x
  auto factor = [&](Zmm Half::*m, Opmask Half::*when, double yes, double no) {
    both([&](Half& h) { vbroadcastsd(h.*m, m64(no)); });
    both([&](Half& h) { vbroadcastsd(h.*m | h.*when, m64(yes)); });
  };
  factor(&Half::k, &Half::even, 0.0, 1.0);   // num_t = high ? 0 : 1
  factor(&Half::n, &Half::odd, -1.0, 0.0);   // num_1 = mid ? -1 : 0
  factor(&Half::r, &Half::odd, 1.0, 0.0);    // den_t = mid ? 1 : 0
  factor(&Half::z, &Half::even, 0.0, 1.0);   // den_1 = high ? 0 : 1
  factor(&Half::q, &Half::odd, 1.0, 0.0);    // eighths = mid + high
  both([&](Half& h) { vaddpd(h.q | h.even, h.q, d64(1.0)); });
  both([&](Half& h) { vmulpd(h.k, h.k, h.x); });  // num = num_t t + num_1
  both([&](Half& h) { vaddpd(h.k, h.k, h.n); });
  both([&](Half& h) { vmulpd(h.r, h.r, h.x); });  // den = den_t t + den_1
  both([&](Half& h) { vaddpd(h.r, h.r, h.z); });
  both([&](Half& h) { vdivpd(h.c, h.k, h.r); });  // u
  both([&](Half& h) { vmulpd(h.z, h.c, h.c); });
  both([&](Half& h) { vbroadcastsd(h.p, m64(vm::kAtanCoeffs[0])); });
  for (size_t i = 1; i < std::size(vm::kAtanCoeffs); ++i) {
    both([&](Half& h) { vmulpd(h.p, h.p, h.z); });
    both([&](Half& h) { vaddpd(h.p, h.p, d64(vm::kAtanCoeffs[i])); });
  }
  both([&](Half& h) { vmulpd(h.p, h.c, h.p); });  // atan_poly = u p
  both([&](Half& h) { vmulpd(h.q, h.q, d64(vm::kPio4)); });
  both([&](Half& h) { vaddpd(h.p, h.q, h.p); });  // eighths pi/4 + atan_poly
  vcvtpd2ps(ymm14, halves[0].p);
  vcvtpd2ps(ymm15, halves[1].p);
  vinsertf32x8(zmm15, zmm14, ymm15, 1);
  load(zmm14, a);  // with_sign_of(result, A)
  vpandd(zmm14, zmm14, cst(sign_));
  vpxord(zmm15, zmm15, zmm14);
  store(dst, 15);
}

// vm::log_d on x of both halves (positive normal doubles), into x: the exponent and
// mantissa split by integer arithmetic, then 2 atanh((m - 1) / (m + 1)) as a polynomial.
template <class T>
void Generator<T>::log_d() {
  namespace vm = batch_jit_math::vm;
  constexpr uint64_t kOff = 0x3fe6a09e667f3bcdull;  // vm::log_d's offset, sqrt(1/2)
  both([&](Half& h) { vpaddq(h.k, h.x, i64((uint64_t{1} << 62) - kOff)); });  // u - kOff + 2^62
  both([&](Half& h) { vpsrlq(h.k, h.k, 52); });                              // eb = e + 1024
  both([&](Half& h) { vpsubq(h.n, h.k, i64(1024)); });
  both([&](Half& h) { vpsllq(h.n, h.n, 52); });
  both([&](Half& h) { vpsubq(h.r, h.x, h.n); });                              // m
  both([&](Half& h) { vporq(h.n, h.k, i64(0x4330000000000000ull)); });
  both([&](Half& h) { vsubpd(h.n, h.n, d64(0x1p52)); });
  both([&](Half& h) { vsubpd(h.n, h.n, d64(1024.0)); });                      // e
  both([&](Half& h) { vsubpd(h.r, h.r, d64(1.0)); });                         // f = m - 1
  both([&](Half& h) { vaddpd(h.z, h.r, d64(2.0)); });
  both([&](Half& h) { vdivpd(h.z, h.r, h.z); });                              // s = f / (2 + f)
  both([&](Half& h) { vmulpd(h.q, h.z, h.z); });                              // z = s^2
  both([&](Half& h) { vbroadcastsd(h.p, m64(vm::kLogCoeffs[0])); });
  for (size_t i = 1; i < std::size(vm::kLogCoeffs); ++i) {
    both([&](Half& h) { vmulpd(h.p, h.p, h.q); });
    both([&](Half& h) { vaddpd(h.p, h.p, d64(vm::kLogCoeffs[i])); });
  }
  both([&](Half& h) { vmulpd(h.z, h.z, d64(2.0)); });
  both([&](Half& h) { vmulpd(h.z, h.z, h.p); });                              // ln m = 2 s p
  both([&](Half& h) { vmulpd(h.c, h.n, d64(vm::kLn2b + vm::kLn2c)); });
  both([&](Half& h) { vaddpd(h.c, h.z, h.c); });
  both([&](Half& h) { vmulpd(h.p, h.n, d64(vm::kLn2a)); });
  both([&](Half& h) { vaddpd(h.x, h.p, h.c); });                              // e ln2a + (ln m + e ln2bc)
}

// vm::pow_lanes on 16 floats of A (clobbered) with a constant exponent y, stored to dst's
// register: a lane < n whose base is not positive and finite sends the batch to the lane
// loops (powf there). Integer y, 1 <= |y| <= kPowIntMax: pow_int_d's products (and the
// reciprocal); otherwise e^(y ln x), clamped as pow_f when |y| > kPowSmallY. (Lanes past
// n compute on whatever they hold: no one reads them.) Uses zmm0-15 and k1-k5.
template <class T>
void Generator<T>::pow_f(const Zmm& A, int dst, float y) {
  namespace vm = batch_jit_math::vm;
  vcmpps(k1, A, cst(zero_), kGtOQ);
  vcmpps(k1 | k1, A, f32(__builtin_inff()), kLtOQ);  // k1: log_regular
  kandnw(k2, k1, k7);
  kortestw(k2, k2);
  jnz(bail_, T_NEAR);
  widen(A);
  if (std::fabs(y) <= vm::kPowIntMax && y == std::trunc(y) && y != 0) {
    const int m = static_cast<int>(std::fabs(y));
    bool first = true;  // r (member k) = the product so far, base (member x) squared
    for (int e = m; e != 0; e >>= 1) {
      if (e & 1) {
        if (first) both([&](Half& h) { vmovapd(h.k, h.x); });
        else both([&](Half& h) { vmulpd(h.k, h.k, h.x); });
        first = false;
      }
      if (e > 1) both([&](Half& h) { vmulpd(h.x, h.x, h.x); });
    }
    if (y < 0) {
      both([&](Half& h) { vbroadcastsd(h.p, m64(1.0)); });
      both([&](Half& h) { vdivpd(h.k, h.p, h.k); });
    }
    store_halves(&Half::k, dst);
    return;
  }
  log_d();
  both([&](Half& h) { vmulpd(h.x, h.x, d64(static_cast<double>(y))); });  // v = y ln x
  if (std::fabs(y) > vm::kPowSmallY) {
    // pow_f's clamp of v to +-200, with its float decisions and 0/1 factors:
    // v inside + limit (1 - inside), inside = |float(v)| <= 200, limit = +-200 by sign
    for (int i = 0; i < 2; ++i) {
      Half& h = halves[i];
      const Xbyak::Ymm vf(h.z.getIdx());
      vcvtpd2ps(vf, h.x);
      vandps(Xbyak::Ymm(h.q.getIdx()), vf, ptr_b[rip + abs_]);
      vcmpps(h.odd, Xbyak::Ymm(h.q.getIdx()), ptr_b[rip + pooled(std::bit_cast<uint32_t>(200.0f), 4)], kLeOQ);
      vcmpps(h.even, vf, ptr_b[rip + zero_], kGtOQ);
    }
    both([&](Half& h) { vbroadcastsd(h.p, m64(0.0)); });
    both([&](Half& h) { vbroadcastsd(h.p | h.odd, m64(1.0)); });  // inside
    both([&](Half& h) { vbroadcastsd(h.q, m64(1.0)); });
    both([&](Half& h) { vsubpd(h.q, h.q, h.p); });  // 1 - inside
    both([&](Half& h) { vbroadcastsd(h.r, m64(-200.0)); });
    both([&](Half& h) { vbroadcastsd(h.r | h.even, m64(200.0)); });  // limit
    both([&](Half& h) { vmulpd(h.x, h.x, h.p); });
    both([&](Half& h) { vmulpd(h.r, h.r, h.q); });
    both([&](Half& h) { vaddpd(h.x, h.x, h.r); });
  }
  exp_d();
  store_halves(&Half::p, dst);
}

// vm::sincos_f on 16 floats of A: for each (dst, quarter) of outs, sin(A) (quarter 0) or
// cos(A) (quarter 1) stored to dst's register. Each half is widened to 8 doubles and put
// through the same double ops in the same order, the two halves interleaved (Horner's
// rule is a chain of dependent steps); sin A and cos A share the range reduction (cos
// only adds 1 to the quadrant) and both polynomials. Outputs of one kind only go through
// lone_polynomials one by one. Uses zmm0-15 and k1-k5.
template <class T>
void Generator<T>::sincos(const Zmm& A, const std::vector<std::pair<int, uint64_t>>& outs) {
  namespace vm = batch_jit_math::vm;
  // |a| > 2^20 and finite in a lane < n: the batch goes to the lane loops (libm there).
  vpandd(zmm1, A, cst(abs_));
  vcmpps(k1 | k7, zmm1, f32(vm::kTrigMax), kGtOQ);
  vcmpps(k1 | k1, zmm1, f32(__builtin_inff()), kLtOQ);
  kortestw(k1, k1);
  jnz(bail_, T_NEAR);
  bool quarters[2] = {false, false};
  for (const auto& o : outs) quarters[o.second & 1] = true;
  if (!(quarters[0] && quarters[1])) {
    for (const auto& [dst, quarter] : outs) {  // one operand's sines (or cosines) twice
      const std::vector<Lone> one = {{-1, dst, quarter}};
      lone_polynomials(one);
    }
    return;
  }
  widen(A);
  reduce(vm::k2OverPi, vm::kPio2a, vm::kPio2b, vm::kPio2c);
  both([&](Half& h) { vmulpd(h.z, h.r, h.r); });  // z
  {
    // sin x and cos x: every lane needs both polynomials once (the parity of its quadrant
    // picks which one each result uses), so both are computed unmasked: sine-form
    // (1 + z S) r into p and cosine-form 1 + z C into q.
    both([&](Half& h) { vbroadcastsd(h.p, m64(vm::kSinCoeffs[0])); });
    both([&](Half& h) { vbroadcastsd(h.q, m64(vm::kCosCoeffsNegated[0])); });
    for (size_t i = 1; i < std::size(vm::kSinCoeffs); ++i) {
      both([&](Half& h) { vmulpd(h.p, h.p, h.z); });
      both([&](Half& h) { vmulpd(h.q, h.q, h.z); });
      both([&](Half& h) { vaddpd(h.p, h.p, d64(vm::kSinCoeffs[i])); });
      both([&](Half& h) { vaddpd(h.q, h.q, d64(vm::kCosCoeffsNegated[i])); });
    }
    both([&](Half& h) { vmulpd(h.p, h.z, h.p); });
    both([&](Half& h) { vmulpd(h.q, h.z, h.q); });
    both([&](Half& h) { vaddpd(h.p, h.p, d64(1.0)); });
    both([&](Half& h) { vaddpd(h.q, h.q, d64(1.0)); });
    both([&](Half& h) { vmulpd(h.p, h.p, h.r); });
    for (const auto& [dst, quarter_binding] : outs) {
      const auto quarter = quarter_binding;  // clang before 16 cannot capture a structured binding
      both([&](Half& h) {  // n: this result's quadrant, x: its value
        if (quarter) vpaddq(h.n, h.k, i64(quarter));
        else vmovdqa64(h.n, h.k);
      });
      both([&](Half& h) { vptestmq(h.odd, h.n, i64(1)); });
      both([&](Half& h) { vblendmpd(h.x | h.odd, h.p, h.q); });
      store_sincos(&Half::n, &Half::x, dst);
    }
  }
}

template <class T>
void Generator<T>::load_sincos_coefficients() {
  namespace vm = batch_jit_math::vm;
  static_assert(kCoefficientRegs + 2 * kSteps <= 32);
  for (int i = 1; i <= kSteps; ++i) {
    vbroadcastsd(sin_coefficient(i), m64(vm::kSinCoeffs[i]));
    vbroadcastsd(cos_coefficient(i), m64(vm::kCosCoeffsNegated[i]));
  }
}

// vm::sincos_f for one or two lone sin/cos: their four (or two) halves' chains
// interleaved, one instruction at a time — a lone sine alone leaves the FP units idle
// while its Horner chain waits. The range limit checked for both operands first (so
// nothing is stored before a batch goes back), then each result stored in order.
template <class T>
void Generator<T>::lone_sincos(const std::vector<Lone>& ops) {
  namespace vm = batch_jit_math::vm;
  for (size_t o = 0; o < ops.size(); ++o) {  // each operand into its first half's x
    const Zmm& A = lone_halves_[2 * o].x;
    load(A, ops[o].a);
    vpandd(lone_halves_[2 * o].k, A, cst(abs_));
    vcmpps(k1 | k7, lone_halves_[2 * o].k, f32(vm::kTrigMax), kGtOQ);
    vcmpps(k1 | k1, lone_halves_[2 * o].k, f32(__builtin_inff()), kLtOQ);
    kortestw(k1, k1);
    jnz(bail_, T_NEAR);
  }
  lone_polynomials(ops);
}

// The rest of lone_sincos, from the operands in the first halves' x; with a == -1 (one
// op), from zmm14 into halves[]-free registers as well.
template <class T>
void Generator<T>::lone_polynomials(const std::vector<Lone>& ops) {
  namespace vm = batch_jit_math::vm;
  if (ops[0].a < 0) vmovaps(lone_halves_[0].x, zmm14);  // sincos()'s operand
  const std::span<Half> hs(lone_halves_, 2 * ops.size());
  for (size_t o = 0; o < ops.size(); ++o) {  // widen: the upper half first (A is x of the lower)
    Half &lo = lone_halves_[2 * o], &hi = lone_halves_[2 * o + 1];
    vextractf32x8(Xbyak::Ymm(hi.x.getIdx()), lo.x, 1);
    vcvtps2pd(hi.x, Xbyak::Ymm(hi.x.getIdx()));
    vcvtps2pd(lo.x, Xbyak::Ymm(lo.x.getIdx()));
  }
  reduce(vm::k2OverPi, vm::kPio2a, vm::kPio2b, vm::kPio2c, hs);
  each(hs, [&](Half& h) { vmulpd(h.z, h.r, h.r); });
  for (size_t o = 0; o < ops.size(); ++o)
    if (ops[o].quarter) each(hs.subspan(2 * o, 2), [&](Half& h) { vpaddq(h.q, h.k, i64(ops[o].quarter)); });
  each(hs, [&](Half& h) { vptestmq(h.odd, h.q, i64(1)); });  // odd quadrants: the cosine
  each(hs, [&](Half& h) { vpxorq(h.p, h.p, h.p); });          // sel(odd, C0, 0)
  each(hs, [&](Half& h) { vbroadcastsd(h.p | h.odd, m64(vm::kCosCoeffsNegated[0])); });
  for (int i = 1; i <= kSteps; ++i) {
    each(hs, [&](Half& h) { vblendmpd(h.c | h.odd, sin_coefficient(i), cos_coefficient(i)); });
    each(hs, [&](Half& h) { vmulpd(h.p, h.p, h.z); });
    each(hs, [&](Half& h) { vaddpd(h.p, h.p, h.c); });
  }
  each(hs, [&](Half& h) { vmulpd(h.p, h.z, h.p); });  // u = 1 + z p
  each(hs, [&](Half& h) { vaddpd(h.p, h.p, d64(1.0)); });
  each(hs, [&](Half& h) { vblendmpd(h.c | h.odd, h.r, d64(1.0)); });  // v = u * (odd ? 1 : r)
  each(hs, [&](Half& h) { vmulpd(h.p, h.p, h.c); });
  each(hs, [&](Half& h) { vpandq(h.q, h.q, i64(2)); });  // quadrants 2 and 3: negated
  each(hs, [&](Half& h) { vpsllq(h.q, h.q, 62); });
  each(hs, [&](Half& h) { vpxorq(h.p, h.p, h.q); });
  for (size_t o = 0; o < ops.size(); ++o) {
    const Half &lo = lone_halves_[2 * o], &hi = lone_halves_[2 * o + 1];
    vcvtpd2ps(Xbyak::Ymm(lo.p.getIdx()), lo.p);
    vcvtpd2ps(Xbyak::Ymm(hi.p.getIdx()), hi.p);
    vinsertf32x8(lo.p, lo.p, Xbyak::Ymm(hi.p.getIdx()), 1);
    store(ops[o].dst, lo.p.getIdx());
  }
}

template void Generator<float>::store_sincos(Zmm Half::*q, Zmm Half::*v, int dst);
template void Generator<double>::store_sincos(Zmm Half::*q, Zmm Half::*v, int dst);
template void Generator<float>::widen(const Zmm& A);
template void Generator<double>::widen(const Zmm& A);
template void Generator<float>::reduce(double inv, double c1, double c2, double c3, std::span<Half> hs);
template void Generator<double>::reduce(double inv, double c1, double c2, double c3, std::span<Half> hs);
template void Generator<float>::store_halves(Zmm Half::*v, int dst);
template void Generator<double>::store_halves(Zmm Half::*v, int dst);
template void Generator<float>::exp_d();
template void Generator<double>::exp_d();
template void Generator<float>::exp_f(const Zmm& A, int dst);
template void Generator<double>::exp_f(const Zmm& A, int dst);
template void Generator<float>::atan_f(const Zmm& A, int a, int dst);
template void Generator<double>::atan_f(const Zmm& A, int a, int dst);
template void Generator<float>::log_d();
template void Generator<double>::log_d();
template void Generator<float>::pow_f(const Zmm& A, int dst, float y);
template void Generator<double>::pow_f(const Zmm& A, int dst, float y);
template void Generator<float>::sincos(const Zmm& A, const std::vector<std::pair<int, uint64_t>>& outs);
template void Generator<double>::sincos(const Zmm& A, const std::vector<std::pair<int, uint64_t>>& outs);
template void Generator<float>::load_sincos_coefficients();
template void Generator<double>::load_sincos_coefficients();
template void Generator<float>::lone_sincos(const std::vector<Lone>& ops);
template void Generator<double>::lone_sincos(const std::vector<Lone>& ops);
template void Generator<float>::lone_polynomials(const std::vector<Lone>& ops);
template void Generator<double>::lone_polynomials(const std::vector<Lone>& ops);

}  // namespace hfx::jit::detail
#endif
