// Dead code elimination and register renumbering: the last step of compilation.
#include <algorithm>
#include <atomic>

#include "emitter.h"
#include "liveness.h"
#include "operands.h"

namespace hfx {

namespace {

// Nothing is decided at compile time; an expansion's checks go with their owners.
struct CompileHooks {
  static constexpr bool kOwnersDecide = true;
  uint8_t* live;
  uint8_t choice(size_t) const { return 0; }
  bool disarmed(const Instr&, size_t) const { return false; }
  void keep(size_t pc) { live[pc] = 1; }
  void keep_choice(size_t) {}
};

}  // namespace

std::vector<uint8_t> live_code(const Tape& t, const std::vector<int>& outputs) {
  std::vector<uint8_t> live(t.code.size(), 0), live_reg(t.num_regs, 0);
  for (int r : outputs)
    if (r >= 0) live_reg[r] = 1;
  CompileHooks hooks{live.data()};
  mark_live<LiveFlow::kJumps>(t, live_reg.data(), hooks);
  return live;
}

std::vector<Instr> compact_code(const Tape& t, const std::vector<uint8_t>& live) {
  const size_t n = t.code.size();
  std::vector<int> new_index(n + 1, 0);
  std::vector<Instr> code;
  for (size_t i = 0; i < n; ++i) {
    new_index[i] = static_cast<int>(code.size());
    if (live[i]) code.push_back(t.code[i]);
  }
  new_index[n] = static_cast<int>(code.size());
  for (Instr& in : code)
    if (in.op == Op::Jump || in.op == Op::JumpIfNot) in.b = new_index[in.b];
  return code;
}

void finalize_tape(Emitter& em, bool dce) {
  Tape& t = em.tape();
  const size_t n = t.code.size();
  std::vector<int> outputs = t.s_out_regs;
  outputs.push_back(t.f_reg);
  const std::vector<uint8_t> live = dce ? live_code(t, outputs) : std::vector<uint8_t>(n, 1);
  std::vector<Instr> code = compact_code(t, live);

  // Renumber: used constants first, then x, s_in, then the rest in order of definition.
  std::vector<int> map(t.num_regs, -1);
  std::vector<double> constants;
  int next = 0;
  auto use = [&](int r) {
    if (r >= 0 && em.is_const(r) && map[r] < 0) {
      map[r] = next++;
      constants.push_back(em.const_values()[r]);
    }
  };
  for (const Instr& in : code) for_each_reg(static_cast<const Tape&>(t), in, use, use);
  use(t.f_reg);
  for (int r : t.s_out_regs) use(r);
  auto assign = [&](int r) {
    if (r >= 0 && map[r] < 0) map[r] = next++;
  };
  for (int r : t.x_regs) assign(r);
  for (int r : t.s_in_regs) assign(r);
  for (const Instr& in : code) for_each_reg(static_cast<const Tape&>(t), in, assign, assign);
  assign(t.f_reg);
  for (int r : t.s_out_regs) assign(r);

  auto remap = [&](int32_t& r) {
    if (r >= 0) r = map[r];
  };
  for (Instr& in : code) for_each_reg(t, in, remap, remap);
  for (int32_t& r : t.x_regs) remap(r);
  for (int32_t& r : t.s_in_regs) remap(r);
  remap(t.f_reg);
  for (int32_t& r : t.s_out_regs) remap(r);
  t.code = std::move(code);
  t.constant_pool = std::make_shared<const std::vector<double>>(std::move(constants));
  t.has_jumps = false;
  for (const Instr& in : t.code) t.has_jumps |= in.op == Op::Jump || in.op == Op::JumpIfNot;
  t.num_regs = next;
  // Single assignment (no register written twice) lets pruning rename registers freely.
  std::vector<uint8_t> written(t.num_regs, 0);
  t.single_assignment = true;
  static std::atomic<uint64_t> families{0};
  t.family = ++families;
  for (const Instr& in : t.code)
    for_each_reg(static_cast<const Tape&>(t), in, [](int) {}, [&](int r) {
      if (r < 0) return;
      if (written[r]) t.single_assignment = false;
      written[r] = 1;
    });
}

}  // namespace hfx
