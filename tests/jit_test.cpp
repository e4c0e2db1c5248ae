// The batch JIT (core/src/eval/batch_jit.h) against the lane loops it replaces: the same
// value bits (NaN, -0 and infinities included), the same error codes and messages, in float
// and double, on random tapes of every compiled op (registers written more than once, read
// before written, more live values than the CPU has registers, guarded and disarmed checks,
// batches that are not a multiple of the vector width), on every corpus model, on
// prospero and through the box sampler's pruned tapes.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

#include "eval/batch_jit.h"
#include "eval/batch_jit_value.h"
#include "hfx/batch.h"
#include "hfx/sampler.h"
#include "test_util.h"

using namespace hfx;
using namespace hfx::test;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::numeric_limits<double>::quiet_NaN();

const Op kCompiledOps[] = {Op::Mov,   Op::Neg,  Op::Abs,    Op::Sqrt,  Op::SqrtRaw, Op::Square, Op::Sign,
                           Op::Ceil,  Op::Floor, Op::Int,   Op::Frac,  Op::Truth,   Op::Not,    Op::Add,
                           Op::Sub,   Op::Mul,  Op::Div,    Op::DivRaw, Op::Max,    Op::Min,    Op::Union,
                           Op::Inter, Op::Diff, Op::Lt,     Op::Gt,    Op::Le,      Op::Ge,     Op::Eq,
                           Op::Ne,    Op::And,  Op::Or,     Op::Select, Op::Assert, Op::AssertNotNaN,
                           Op::AssertFinite};

// A random straight-line tape of `length` compiled ops (with `trig`, also sin, cos, exp,
// UnionHypot, atan and pow with a constant exponent, which are compiled in float only) over
// x[1..3], s[1..s_dim] and constants at the edges of every op's rules (eps, +-0,
// infinities, NaN, float's range, sin/cos's 2^20, pow's integer exponents and its clamp
// beyond 6.5); with `unwritten`, also
// registers that are read before the tape writes them; with `ssa`, every register is written
// once (Tape::single_assignment: the JIT may then reorder ops around sin/cos).
std::shared_ptr<Tape> random_tape(std::mt19937& rng, int length, bool trig = false, bool unwritten = true,
                                  bool ssa = false) {
  auto t = std::make_shared<Tape>();
  const std::vector<double> k = {0,    -0.0, 1,    -1,   2,      0.5,     1e-6, 9.9999e-7, 1.00001e-6, -1e-6,
                                 kInf, -kInf, kNaN, 1e30, -3.25, 1e-40, 3.4e38, 1e300,     0.3,        7,
                                 1e6,  -2e5, -1500, 1500, 3, 4, 8, -8, -5, 9, 4.0 / 3, 6.5, 6.50001, -6.75};
  // pow's exponents: the finite ones (an Inf or NaN exponent is not compiled)
  std::vector<int32_t> exponents;
  for (size_t i = 0; i < k.size(); ++i)
    if (std::isfinite(static_cast<float>(k[i]))) exponents.push_back(static_cast<int32_t>(i));
  t->constant_pool = std::make_shared<const std::vector<double>>(k);
  const int nk = static_cast<int>(k.size());
  t->x_dim = 3;
  t->s_dim = static_cast<int>(rng() % 3);
  int next = nk;
  for (int i = 0; i < t->x_dim; ++i) t->x_regs.push_back(next++);
  for (int i = 0; i < t->s_dim; ++i) t->s_in_regs.push_back(next++);
  const int first_work = next;
  // A few registers that are read before anything writes them (zeros, then what the
  // previous batch left there), as a tape that reuses registers can have.
  next += unwritten && !ssa ? static_cast<int>(rng() % 3) : 0;
  auto operand = [&]() -> int32_t {
    const unsigned pick = rng() % 10;
    if (pick == 0) return static_cast<int32_t>(rng() % nk);
    if (pick < 6 && next > first_work) return next - 1 - static_cast<int32_t>(rng() % std::min(next - first_work, 4));
    return static_cast<int32_t>(rng() % next);  // anything so far: many values stay live
  };
  for (int i = 0; i < length; ++i) {
    Instr in;
    const Op float_only[] = {Op::Sin, Op::Cos, Op::Exp, Op::UnionHypot, Op::PowRaw, Op::Atan};
    in.op = trig && rng() % 6 == 0 ? float_only[rng() % std::size(float_only)]
                                   : kCompiledOps[rng() % std::size(kCompiledOps)];
    const int arity = op_info(in.op).arity;
    in.a = operand();
    if (in.op == Op::PowRaw && rng() % 4 != 0) {  // mostly of |a|: a negative base sends the batch back
      t->code.push_back({Op::Abs, next, in.a});
      in.a = next++;
    }
    if (arity >= 2) in.b = in.op == Op::PowRaw ? exponents[rng() % exponents.size()] : operand();
    if (arity >= 3) in.c = operand();
    if (op_info(in.op).flags & kOpErr) {
      const unsigned g = rng() % 6;
      in.guard = g == 0 ? kGuardNever : g == 1 ? operand() : kGuardAlways;
    }
    if (is_check(in.op)) {
      in.b = static_cast<int32_t>(t->strings.size());
      t->strings.push_back("check " + std::to_string(i));
    } else if (!ssa && rng() % 5 == 0 && next > first_work) {
      in.dst = first_work + static_cast<int32_t>(rng() % (next - first_work));  // written again
    } else {
      in.dst = next++;
    }
    t->code.push_back(in);
    if ((in.op == Op::Sin || in.op == Op::Cos) && rng() % 2) {  // its partner: sin x and cos x
      Instr partner = in;
      partner.op = in.op == Op::Sin ? Op::Cos : Op::Sin;
      partner.dst = next++;
      t->code.push_back(partner);
    }
  }
  int32_t last = -1;
  for (const Instr& in : t->code)
    if (in.dst >= 0) last = in.dst;
  t->f_reg = last >= 0 ? last : first_work;
  for (int i = 0; i < t->s_dim; ++i) t->s_out_regs.push_back(static_cast<int32_t>(rng() % next));
  t->num_regs = next;
  t->single_assignment = ssa;
  return t;
}

// Two calls (the second batch sees what the first left in the registers).
template <class T>
BatchOutcome<T> run(const std::shared_ptr<const Tape>& tape, bool jit, const std::vector<std::vector<T>>& x,
           const std::vector<std::vector<T>>& s_in) {
  set_batch_jit(jit);
  BatchEvaluator<T> ev(tape);
  set_batch_jit(true);
  const size_t n = x.empty() ? 0 : x[0].size();
  BatchOutcome<T> r(n, tape->s_dim);
  std::vector<const T*> xp, sp;
  const std::vector<T*> op = r.s_pointers();
  for (auto& c : x) xp.push_back(c.data());
  for (auto& c : s_in) sp.push_back(c.data());
  const size_t half = n / 2;
  for (size_t start : {size_t(0), half}) {
    const size_t m = start == 0 ? half : n - half;
    std::vector<const T*> xs, ss;
    std::vector<T*> os;
    for (auto* p : xp) xs.push_back(p + start);
    for (auto* p : sp) ss.push_back(p + start);
    for (auto* p : op) os.push_back(p + start);
    ev.eval(m, xs.data(), ss.empty() ? nullptr : ss.data(), r.f.data() + start, os.empty() ? nullptr : os.data(),
            r.errors.data() + start, r.messages.data() + start);
  }
  return r;
}

template <class T>
bool same_bits(T a, T b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Lane-loop and compiled runs agree everywhere; returns the number of points that failed.
template <class T>
size_t expect_same(const std::shared_ptr<const Tape>& tape, const std::vector<std::vector<T>>& x,
                   const std::vector<std::vector<T>>& s_in, const std::string& what) {
  const BatchOutcome<T> a = run<T>(tape, false, x, s_in), b = run<T>(tape, true, x, s_in);
  size_t failed = 0, shown = 0;
  for (size_t i = 0; i < a.f.size(); ++i) {
    failed += a.errors[i] != kBatchOk;
    const char *ma = a.messages[i], *mb = b.messages[i];
    bool ok = a.errors[i] == b.errors[i] && same_bits(a.f[i], b.f[i]) &&
              (ma == mb || (ma && mb && !std::strcmp(ma, mb)));
    for (int m = 0; m < tape->s_dim; ++m) ok = ok && same_bits(a.s[m][i], b.s[m][i]);
    if (!ok && shown++ < 3)
      ADD_FAILURE() << what << " point " << i << ": lanes f=" << a.f[i] << " err=" << a.errors[i] << ", jit f=" << b.f[i]
                    << " err=" << b.errors[i] << "\n"
                    << disassemble(*tape);
  }
  return failed;
}

// Uniform values; with `special`, also edge values (one in six) and, rarely (one in 3000),
// one beyond sin/cos's 2^20, so that some batches go back to the lane loops.
template <class T>
std::vector<std::vector<T>> random_values(std::mt19937& rng, int dim, size_t n, double lo, double hi, bool special) {
  const double edge[] = {0, -0.0, 1e-6, -1e-6, 9.9999e-7, kInf, -kInf, kNaN, 1e30, -1e30, 1, -1, 0.5, 1.5e6};
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<std::vector<T>> v(dim, std::vector<T>(n));
  for (auto& c : v)
    for (auto& e : c)
      e = static_cast<T>(special && rng() % 3000 == 0 ? -3e6
                         : special && rng() % 6 == 0 ? edge[rng() % (std::size(edge) - 1)]
                                                     : u(rng));
  return v;
}

// Enough points that the first call compiles (jit::Cache::kCompileAfter), and a tail.
constexpr size_t kPoints = 2 * jit::Cache<float>::kCompileAfter + 37;

}  // namespace

TEST(Jit, CompilesTheOpsItClaims) {
  if (!batch_jit_supported()) GTEST_SKIP() << "no batch JIT in this build or on this CPU";
  std::mt19937 rng(1);
  for (int i = 0; i < 20; ++i) {
    auto tape = random_tape(rng, 40);
    EXPECT_NE(jit::compile<float>(*tape), nullptr) << disassemble(*tape);
    EXPECT_NE(jit::compile<double>(*tape), nullptr);
    auto trig = random_tape(rng, 40, true, false, i % 2 == 0);
    EXPECT_NE(jit::compile<float>(*trig), nullptr) << disassemble(*trig);
  }
  // sin, cos, exp, atan and pow only in float (the double batch calls libm); not log, nor loops,
  // nor a pow whose exponent is not a constant.
  Compiled c = compile_text("m(x[3], a[1]) { m = sin(x[1]) - cos(x[2]) + exp(x[3]); }");
  ASSERT_TRUE(c.tape) << c.messages;
  EXPECT_NE(jit::compile<float>(*c.tape), nullptr);
  EXPECT_EQ(jit::compile<double>(*c.tape), nullptr);
  Compiled p = compile_text("m(x[3], a[1]) { array c[3]; c = [0, 0, 0]; m = hfSuperell(x, c, 1, 2, 3, 0.5, 1.5); }");
  ASSERT_TRUE(p.tape) << p.messages;
  EXPECT_NE(jit::compile<float>(*p.tape), nullptr) << disassemble(*p.tape);
  EXPECT_EQ(jit::compile<double>(*p.tape), nullptr);
  Compiled v = compile_text("m(x[3], a[1]) { array c[3]; c = [0, 0, 0]; m = hfSuperell(x, c, 1, 2, 3, 0.5, x[1]); }");
  ASSERT_TRUE(v.tape) << v.messages;
  EXPECT_EQ(jit::compile<float>(*v.tape), nullptr);
  Compiled e = compile_text("m(x[3], a[1]) { m = log(x[1] * x[1] + 1) - x[2]; }");
  ASSERT_TRUE(e.tape) << e.messages;
  EXPECT_EQ(jit::compile<float>(*e.tape), nullptr);
  Compiled w = compile_text("m(x[3], a[1]) { i = 0; while (i < x[1]) loop i = i + 1; endloop; m = i - 3; }");
  ASSERT_TRUE(w.tape) << w.messages;
  EXPECT_EQ(jit::compile<float>(*w.tape), nullptr);
}

// The op kernels recorded as the JIT's steps (eval/batch_jit_value.h): what the JIT lacks
// is not a constant expression, so a compiled op whose kernel calls it does not build.
template <Op O>
concept JitRecords = requires { typename std::integral_constant<int, jit::detail::jit_value::plan<O>().size>; };
static_assert(JitRecords<Op::Union> && JitRecords<Op::Select> && JitRecords<Op::Sign> && JitRecords<Op::Or>);
static_assert(!JitRecords<Op::Exp> && !JitRecords<Op::Pow> && !JitRecords<Op::Mod> && !JitRecords<Op::Atan2>);

// The steps of each compiled op: one instruction each (Sign's: its four), the short forms of
// select(a > b, a, b), select(m, 1, 0), select(m, 0, 1), -a and fabs(a) included.
TEST(Jit, KernelStepsAreTheShortForms) {
  using namespace jit::detail;
  using jit_value::Kind, jit_value::kPlan;
  struct Expected {
    Op op;
    int size, want;
  };
#define HFX_STEPS(op, n) {Op::op, kPlan<Op::op>.size, n}
  const Expected steps[] = {
      HFX_STEPS(Mov, 1),   HFX_STEPS(Neg, 1),   HFX_STEPS(Abs, 1),    HFX_STEPS(Sqrt, 2),  HFX_STEPS(SqrtRaw, 1),
      HFX_STEPS(Square, 1), HFX_STEPS(Sign, 1), HFX_STEPS(Ceil, 1),   HFX_STEPS(Floor, 1), HFX_STEPS(Int, 1),
      HFX_STEPS(Frac, 2),  HFX_STEPS(Truth, 3), HFX_STEPS(Not, 3),    HFX_STEPS(Add, 1),   HFX_STEPS(Sub, 1),
      HFX_STEPS(Mul, 1),   HFX_STEPS(Div, 1),   HFX_STEPS(DivRaw, 1), HFX_STEPS(Max, 1),   HFX_STEPS(Min, 1),
      HFX_STEPS(Union, 6), HFX_STEPS(Inter, 6), HFX_STEPS(Diff, 6),   HFX_STEPS(Lt, 2),    HFX_STEPS(Gt, 2),
      HFX_STEPS(Le, 2),    HFX_STEPS(Ge, 2),    HFX_STEPS(Eq, 4),     HFX_STEPS(Ne, 4),    HFX_STEPS(And, 5),
      HFX_STEPS(Or, 6),    HFX_STEPS(Select, 2)};
#undef HFX_STEPS
  for (const Expected& e : steps) EXPECT_EQ(e.size, e.want) << op_info(e.op).name;
  EXPECT_EQ(kPlan<Op::Max>.steps[0].kind, Kind::Max);
  EXPECT_EQ(kPlan<Op::Min>.steps[0].kind, Kind::Min);
  EXPECT_EQ(kPlan<Op::Neg>.steps[0].kind, Kind::Neg);
  EXPECT_EQ(kPlan<Op::Lt>.steps[1].kind, Kind::OneWhere);
  EXPECT_EQ(kPlan<Op::Not>.steps[1].imm, kNgeUQ);  // one compare, the opposite of >=
  EXPECT_EQ(kPlan<Op::Ne>.steps[2].imm, kNltUQ);
  EXPECT_EQ(kPlan<Op::And>.steps[3].kw, 1);  // the second compare under the first's mask
  // The result is written last, into D; Union's square root first, the operand that needs
  // both scratch registers (Sethi-Ullman).
  const auto& u = kPlan<Op::Union>;
  for (int i = 0; i < u.size; ++i) EXPECT_EQ(u.steps[i].d == jit_value::kD, i == u.size - 1) << i;
  EXPECT_EQ(u.steps[3].kind, Kind::Sqrt);
}

TEST(Jit, RandomTapesBitIdenticalToLaneLoops) {
  if (!batch_jit_supported()) GTEST_SKIP() << "no batch JIT in this build or on this CPU";
  std::mt19937 rng(20261214);
  size_t failed = 0, points = 0;
  for (int i = 0; i < 120; ++i) {
    const int length = i < 60 ? 5 + int(rng() % 30) : 60 + int(rng() % 200);  // the long ones spill
    auto tape = random_tape(rng, length);
    const bool special = i % 2 == 0;
    auto x = random_values<float>(rng, 3, kPoints, -3, 3, special);
    auto s = random_values<float>(rng, tape->s_dim, kPoints, -2, 2, special);
    failed += expect_same<float>(tape, x, s, "float tape " + std::to_string(i));
    if (tape->s_dim > 0) {  // no s[] given: zeros (a kernel reads a zero array for them)
      failed += expect_same<float>(tape, x, {}, "float tape without s " + std::to_string(i));
      points += kPoints;
    }
    // i % 4 == 0: read before written (not compiled); odd i: single assignment (reordered)
    auto trig = random_tape(rng, length, true, i % 4 == 0, i % 2 == 1);
    failed += expect_same<float>(trig, random_values<float>(rng, 3, kPoints, -30, 30, special),
                                 random_values<float>(rng, trig->s_dim, kPoints, -2, 2, special),
                                 "float tape with sin/cos " + std::to_string(i));
    auto xd = random_values<double>(rng, 3, kPoints, -3, 3, special);
    auto sd = random_values<double>(rng, tape->s_dim, kPoints, -2, 2, special);
    failed += expect_same<double>(tape, xd, sd, "double tape " + std::to_string(i));
    points += 3 * kPoints;
    if (HasFailure()) break;
  }
  // The tapes exercise the error paths too (guards, first error wins).
  EXPECT_GT(failed, points / 100);
  EXPECT_LT(failed, points);
}

// The vector math's edges in float: exp's clamp at +-200 and its 2^n, sin/cos beyond 2^20
// (the batch goes back to the lane loops) and their quadrants, pow's integer, small and
// clamped exponents with bases of 0, Inf and NaN (back to the lane loops), over wide
// argument ranges.
TEST(Jit, VectorMathAtItsLimitsBitIdenticalToLaneLoops) {
  if (!batch_jit_supported()) GTEST_SKIP() << "no batch JIT in this build or on this CPU";
  std::mt19937 rng(77);
  for (const char* body : {"m = exp(x[1] * 1000) - exp(x[2] * 30) + exp(-x[3]);",
                           "m = sin(x[1] * 100) * cos(x[1] * 100) - cos(x[2]) + sin(x[3] * 4e5);",
                           "m = exp(sin(x[1] * 3)) - cos(exp(x[2]));",
                           // lone sin/cos in twos (mixed kinds), an odd one out, and one that
                           // reads the result of the one before it in the same loop
                           "m = sin(x[1] * 3) + cos(x[2] * 5) - sin(x[3] * 0.5) * cos(sin(x[1]));",
                           "m = cos(sin(x[1] * 2)) * x[2] + sin(x[3]) - cos(x[3] * 9) + cos(x[2] * 4e4);",
                           "m = cos(sin(x[1] * 2)) * x[2];",
                           // atan's three cases around tan(pi/8) and tan(3pi/8), its clamp at 1e30
                           "m = atan(x[1] * 1e31) - atan(x[2] * 0.41421356) * atan(x[3] * 2.41421356) + atan(x[1]);",
                           // exponents 4/3, 4, 3; 1, 8, 8; 1, 40, 40 twice (beyond e^200 and e^-200: the clamp);
                           // 0.8, 10, 12.5; -4, -8, 2
                           "array c[3]; c = [0.5, 0, 0]; m = hfSuperell(x, c, 1, 2, 3, 0.5, 1.5);",
                           "array c[3]; c = [0.5, 0, 0]; m = hfSuperell(x, c, 0.1, 2, 30, 0.25, 2);",
                           "array c[3]; c = [0.5, 0, 0]; m = hfSuperell(x, c, 1e-3, 1e3, 3, 0.05, 2);",
                           "array c[3]; c = [0.5, 0, 0]; m = hfSuperell(x, c, 1e3, 1e3, 3, 0.05, 2);",
                           "array c[3]; c = [0, 0, 0]; m = hfSuperell(x, c, 1e-3, 2, 3, 0.2, 2.5);",
                           "array c[3]; c = [0, 0, 0]; m = hfSuperell(x, c, 1, 2, 3, -0.25, -0.5);"}) {
    Compiled c = compile_text(std::string("m(x[3], a[1]) { ") + body + " }");
    ASSERT_TRUE(c.tape) << c.messages;
    ASSERT_NE(jit::compile<float>(*c.tape), nullptr) << body;
    // with edge values in every vector (pow's bases of 0, Inf, NaN send them back), and without
    for (bool special : {true, false})
      expect_same<float>(c.tape, random_values<float>(rng, 3, kPoints, -3, 3, special), {}, body);
  }
}

TEST(Jit, CorpusModelsBitIdenticalToLaneLoops) {
  if (!batch_jit_supported()) GTEST_SKIP() << "no batch JIT in this build or on this CPU";
  const std::string dir = std::string(HFX_SHARED_DIR) + "/corpus/models";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "../shared/corpus is absent";
  std::mt19937 rng(5);
  int compiled = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::vector<Diagnostic> d;
    auto program = Program::parse_file(e.path().string(), d);
    if (!program) continue;
    for (size_t o = 0; o < program->objects().size(); ++o) {
      auto tape = compile(*program, o, {}, d);
      if (!tape) continue;
      if (!jit::compile<float>(*tape)) continue;
      ++compiled;
      const std::string what = e.path().filename().string() + " object " + std::to_string(o);
      expect_same<float>(tape, random_values<float>(rng, tape->x_dim, kPoints, -10, 10, false),
                         random_values<float>(rng, tape->s_dim, kPoints, -1, 1, false), what);
      if (tape->s_dim > 0)  // no s[] given: zeros (a kernel reads a zero array for them)
        expect_same<float>(tape, random_values<float>(rng, tape->x_dim, kPoints, -10, 10, false), {}, what + ", s = 0");
      expect_same<double>(tape, random_values<double>(rng, tape->x_dim, kPoints, -10, 10, false),
                          random_values<double>(rng, tape->s_dim, kPoints, -1, 1, false), what);
    }
  }
  EXPECT_GT(compiled, 10);  // the corpus's small models are all compiled
}

TEST(Jit, ProsperoBitIdenticalToLaneLoops) {
  if (!batch_jit_supported()) GTEST_SKIP() << "no batch JIT in this build or on this CPU";
  auto tape = prospero_tape();
  if (!tape) GTEST_SKIP() << "../shared/bench is absent";
  ASSERT_NE(jit::compile<float>(*tape), nullptr);  // 7,000 ops: the allocator spills
  std::mt19937 rng(9);
  expect_same<float>(tape, random_values<float>(rng, 2, kPoints, -1, 1, false), {}, "prospero");
}

// The box sampler with and without the JIT: every block the same (the leaves run pruned
// tapes, compiled once they recur).
TEST(Jit, BoxSamplerBlocksIdentical) {
  if (!batch_jit_supported()) GTEST_SKIP() << "no batch JIT in this build or on this CPU";
  Compiled c = compile_text(
      "m(x[3], a[1]) { array c[3], v[3]; c = [0, 0, 0]; v = [-1, -1, -1]; t = hfTorusZ(x, c, 2, 0.5); "
      "b = hfBlock(x, v, 2, 2, 2); m = (t | b) \\ hfSphere(x, c, 1.2) & sqrt(x[1] + 2.5); }");
  ASSERT_TRUE(c.tape) << c.messages;
  auto sample = [&](bool jit) {
    set_batch_jit(jit);
    BoxRequest req = BoxRequest::cube(-3, 3, 96);
    req.threads = 1;
    BoxGrid g = sample_box_dense(c.tape, req);
    set_batch_jit(true);
    return g;
  };
  const BoxGrid a = sample(false), b = sample(true);
  ASSERT_EQ(a.f.size(), b.f.size());
  size_t errors = 0, differ = 0;
  for (size_t q = 0; q < a.f.size(); ++q) {
    differ += !same_bits(a.f[q], b.f[q]) || a.error[q] != b.error[q];
    errors += a.error[q];
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(a.first_error, b.first_error);
  EXPECT_EQ(a.stats.inside, b.stats.inside);
  EXPECT_GT(errors, 0u);  // x[3] / 0 fails where the block is reached
}
