// Executable memory for the JIT's kernels (batch_jit_generator.h).
#include "batch_jit_generator.h"

#ifdef HFX_JIT
#include <mutex>

#include <sys/mman.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace hfx::jit::detail {
namespace {

// Executable memory for the kernels: chunks of a memfd mapped twice, once writable and once
// executable, so no page is both and no kernel needs an mprotect (mapping and protecting
// memory per kernel was most of a small tape's 57 us compile on this VM). Kernels are
// copied in — their code is position-independent: jumps and constants are rip-relative —
// and never freed; past kLimit bytes tapes stay interpreted.
class CodeArena {
 public:
  static constexpr size_t kChunk = size_t(1) << 20;
  static constexpr size_t kLimit = size_t(256) << 20;

  static CodeArena& get() {
    static CodeArena arena;
    return arena;
  }
  // The executable address of a copy of code[0, size), or nullptr.
  const void* copy(const uint8_t* code, size_t size) {
    std::lock_guard<std::mutex> g(lock_);
    const size_t room = (size + 63) & ~size_t(63);
    if (used_ + room > cap_ && !grow(std::max(kChunk, room))) return nullptr;
    std::memcpy(rw_ + used_, code, size);
    const void* p = rx_ + used_;
    used_ += room;
    return p;
  }

 private:
  bool grow(size_t bytes) {
    if (total_ + bytes > kLimit) return false;
    const int fd = static_cast<int>(syscall(SYS_memfd_create, "hfx-jit", MFD_CLOEXEC));
    if (fd < 0) return false;
    void* w = MAP_FAILED;
    void* x = MAP_FAILED;
    if (ftruncate(fd, static_cast<off_t>(bytes)) == 0) {
      w = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
      x = mmap(nullptr, bytes, PROT_READ | PROT_EXEC, MAP_SHARED, fd, 0);
    }
    close(fd);
    if (w == MAP_FAILED || x == MAP_FAILED) {
      if (w != MAP_FAILED) munmap(w, bytes);
      if (x != MAP_FAILED) munmap(x, bytes);
      return false;
    }
    rw_ = static_cast<uint8_t*>(w), rx_ = static_cast<uint8_t*>(x);
    used_ = 0, cap_ = bytes, total_ += bytes;
    return true;
  }

  std::mutex lock_;
  uint8_t* rw_ = nullptr;
  uint8_t* rx_ = nullptr;
  size_t used_ = 0, cap_ = 0, total_ = 0;
};

}  // namespace

const void* copy_to_code_arena(const uint8_t* code, size_t size) { return CodeArena::get().copy(code, size); }

}  // namespace hfx::jit::detail
#endif
