// The JIT's kernels found by content (batch_jit.h's Cache): per evaluator and process-wide.
#include <algorithm>
#include <bit>
#include <climits>
#include <mutex>

#include "batch_jit.h"

namespace hfx::jit {

namespace {

// The value of a constant register that a kernel bakes in: pow's exponent.
bool baked(const Tape& t, const Instr& in, double& value) {
  if (in.op != Op::PowRaw || in.b < 0 || in.b >= static_cast<int>(t.constants().size())) return false;
  value = t.constants()[in.b];
  return true;
}

// CRC32-C of the code's fields in three independent chains (the samplers hash every leaf's
// pruned tape: this is a few cycles per instruction). Only called where supported(), i.e.
// on CPUs with SSE4.2.
__attribute__((target("sse4.2"))) uint64_t hash_of(const Tape& t) {
  auto pack = [](int32_t lo, int32_t hi) {
    return static_cast<uint32_t>(lo) | static_cast<uint64_t>(static_cast<uint32_t>(hi)) << 32;
  };
  uint64_t h0 = t.code.size(), h1 = static_cast<uint32_t>(t.f_reg), h2 = static_cast<uint32_t>(t.num_regs);
  for (const Instr& in : t.code) {
    h0 = __builtin_ia32_crc32di(h0, pack(static_cast<int32_t>(in.op), in.dst));
    h1 = __builtin_ia32_crc32di(h1, pack(in.a, in.b));
    h2 = __builtin_ia32_crc32di(h2, pack(in.c, in.guard));
    if (double e; baked(t, in, e)) h0 = __builtin_ia32_crc32di(h0, std::bit_cast<uint64_t>(e));
  }
  for (int32_t r : t.x_regs) h0 = __builtin_ia32_crc32di(h0, static_cast<uint32_t>(r));
  for (int32_t r : t.s_in_regs) h1 = __builtin_ia32_crc32di(h1, static_cast<uint32_t>(r));
  for (int32_t r : t.s_out_regs) h2 = __builtin_ia32_crc32di(h2, static_cast<uint32_t>(r));
  return (h0 << 32 | h1) ^ (h2 * 0x9e3779b97f4a7c15ull);
}

template <class Key>
bool same(const Key& k, const Tape& t) {
  if (k.code.size() != t.code.size() || k.f_reg != t.f_reg || k.num_regs != t.num_regs || k.x_regs != t.x_regs ||
      k.s_in_regs != t.s_in_regs || k.s_out_regs != t.s_out_regs)
    return false;
  size_t j = 0;
  for (size_t i = 0; i < k.code.size(); ++i) {
    const Instr &x = k.code[i], &y = t.code[i];
    if (x.op != y.op || x.dst != y.dst || x.a != y.a || x.b != y.b || x.c != y.c || x.guard != y.guard) return false;
    if (double e; baked(t, y, e) && !(j < k.baked.size() && std::bit_cast<uint64_t>(k.baked[j++]) == std::bit_cast<uint64_t>(e)))
      return false;
  }
  return j == k.baked.size();
}

template <class Key>
Key key_of(const Tape& t) {
  Key k{t.code, t.x_regs, t.s_in_regs, t.s_out_regs, t.f_reg, t.num_regs, {}};
  for (const Instr& in : t.code)
    if (double e; baked(t, in, e)) k.baked.push_back(e);
  return k;
}

// The kernels compiled so far in this process, for each T. Emptied when it reaches
// kMaxEntries (kernels in use stay alive through their evaluators' shared_ptrs).
template <class T>
struct Store {
  std::mutex lock;
  std::unordered_multimap<uint64_t, std::pair<typename Cache<T>::Key, std::shared_ptr<const Kernel>>> kernels;

  static Store& get() {
    static Store store;
    return store;
  }
  std::shared_ptr<const Kernel> find(uint64_t h, const Tape& t) {
    std::lock_guard<std::mutex> g(lock);
    for (auto [it, end] = kernels.equal_range(h); it != end; ++it)
      if (same(it->second.first, t)) return it->second.second;
    return nullptr;
  }
  std::shared_ptr<const Kernel> find_or_compile(uint64_t h, const Tape& t) {
    if (auto k = find(h, t)) return k;
    std::shared_ptr<const Kernel> k = compile<T>(t);  // outside the lock: another thread may too
    if (!k) return nullptr;
    std::lock_guard<std::mutex> g(lock);
    if (kernels.size() >= Cache<T>::kMaxEntries) kernels.clear();
    kernels.emplace(h, std::make_pair(key_of<typename Cache<T>::Key>(t), k));
    return k;
  }
};

}  // namespace

template <class T>
const Kernel* Cache<T>::find(const Tape& t, size_t n) {
  if (!supported() || !t.straight_line() || t.code.empty()) return nullptr;
  const uint64_t h = hash_of(t);
  if (auto it = compiled_.find(h); it != compiled_.end())
    return it->second.kernel && same(*it->second.key, t) ? it->second.kernel.get() : nullptr;
  // Tapes not compiled yet are only counted, per slot of their hash: a large model prunes
  // thousands of tapes that are never compiled, and an entry (let alone a copy of the code)
  // for each of them cost more in page faults than the whole sampling gains.
  if (counts_.empty()) counts_.assign(kCountSlots, 0);
  uint32_t& count = counts_[h % kCountSlots];
  std::shared_ptr<const Kernel> k;
  if (count == 0) k = Store<T>::get().find(h, t);  // compiled by another evaluator
  if (!k) {
    count = static_cast<uint32_t>(std::min<size_t>(size_t(count) + n, UINT32_MAX));
    if (count < kCompileAfter) return nullptr;
    k = Store<T>::get().find_or_compile(h, t);
  }
  Compiled& c = compiled_[h];  // nullptr: not compilable, not tried again
  if (k) c.key = std::make_unique<Key>(key_of<Key>(t));
  c.kernel = std::move(k);
  return c.kernel.get();
}

template class Cache<float>;
template class Cache<double>;

}  // namespace hfx::jit
