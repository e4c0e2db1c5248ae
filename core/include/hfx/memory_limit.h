// The memory a bake or a mesh may take, estimated before it starts and checked against a
// limit (default: 80% of the machine's physical memory), so that a grid too fine for the
// machine is a clear error at once instead of the kernel's OOM killer hours later.
//
//   uint64_t need = hfx::band_memory_estimate(box, band_voxels, bytes_per_band_voxel, ...);
//   hfx::check_memory(need, job.max_memory, "the bake", kMaxMemoryHint);  // throws
//
// The estimate assumes a surface about as large as its box's faces (exact for a box,
// generous for a convex object, low for a sponge): see docs/robustness.md.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

namespace hfx {

struct MemoryLimitError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// 80% of the physical memory (sysconf), the default limit.
uint64_t default_memory_limit();

// The estimated bytes of a narrow-band grid over nx x ny x nz points: the box's faces in
// voxels, times the band's width in voxels, times `bytes_per_voxel` (every grid's values and
// the tree's overhead), plus `bytes_per_surface_voxel` per voxel of the surface (a mesh's
// vertices and faces).
uint64_t band_memory_estimate(long nx, long ny, long nz, double band_voxels, double bytes_per_voxel,
                              double bytes_per_surface_voxel = 0);

// Throws MemoryLimitError when `estimate` exceeds `limit` (0: default_memory_limit()):
// "<what> needs about 31.2 GB of memory (estimated before it starts), more than the limit of
// 19.0 GB (80% of this machine's memory); use <remedy>, or raise the limit with <how>".
void check_memory(uint64_t estimate, uint64_t limit, const std::string& what, const std::string& how_to_raise,
                  const std::string& remedy = "a coarser grid");

// The memory limit as every host names it, for check_memory's how_to_raise.
inline constexpr const char* kMaxMemoryHint =
    "--max-memory SIZE on the commands (e.g. --max-memory 64G; max_memory, in bytes, in the C API's options and "
    "in Python)";

// "64G", "512M", "2.5G", "1000000" (bytes) -> bytes; false for anything else (or <= 0).
bool parse_byte_size(const std::string& text, uint64_t& bytes);

}  // namespace hfx
