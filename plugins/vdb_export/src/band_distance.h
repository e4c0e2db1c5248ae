// The distances of one narrow-band leaf, from F sampled on the leaf and its one-point apron
// (BoxRequest::apron = 1). No OpenVDB here: level_set.cpp makes the leaf.
//
//   float d[512]; uint8_t on[512];
//   long inside = hfx::vdb::band_distances(block, n, 3 * h, h, false, d, on);
//   // d[(z*8 + y)*8 + x]: signed distance (negative inside), +-width where on[] is 0
//
// Per voxel: -F (runtime errors, non-finite values and points outside the grid count as
// outside, so no NaN gets in and the object is closed at the grid's faces), then |F| /
// |grad F| with central differences (one-sided at the grid's faces), next to a sign change
// capped by the distance to the nearest crossing along an axis (the surface can only be
// closer; the cap keeps CSG creases right, where the gradient estimate fails), clamped to
// the half width. A first-order redistancing at O(1) per voxel; F need not be a distance.
#pragma once
#include <cstdint>

#include "hfx/sampler.h"

namespace hfx::vdb {

inline constexpr int kBandLeaf = kBoxLeaf;              // voxels per side of a leaf
inline constexpr int kBandVoxels = kBandLeaf * kBandLeaf * kBandLeaf;

// `block`: an evaluated block of sample_box with apron 1, of at most kBandLeaf points per
// side; n: the grid's points per axis; width: the half width (model units); h: voxel size.
// Writes distance[] and active[] (1 where |distance| < width) for the leaf's kBandLeaf^3
// voxels, x fastest; voxels beyond the grid get +width, inactive. With seeds_only, only the
// voxels next to a sign change get a distance (the seeds of fast sweeping). Returns the
// number of voxels inside (F > 0).
long band_distances(const BoxBlock& block, const int n[3], float width, float h, bool seeds_only, float* distance,
                    uint8_t* active);

}  // namespace hfx::vdb
