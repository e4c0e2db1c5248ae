// Finding where a model is: the box around every point where F >= 0, by interval culling
// of an octree inside a large search box. Hosts use it when the user gives no --bbox
// (hfx vdb, hfx mesh, hfx pov's contained_by box), through resolve_region (hfx/region.h).
//
//   hfx::BoundsRequest req;                  // search box [-1000, 1000]^3 by default
//   hfx::Bounds b = hfx::find_bounds(tape, req);
//   if (b.status == hfx::Bounds::Unbounded) ... ask the user for --bbox
#pragma once
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "hfx/tape.h"

namespace hfx {

struct BoundsRequest {
  double lo[3] = {-1000, -1000, -1000};  // the search box, on the coordinates axis[0..2]
  double hi[3] = {1000, 1000, 1000};
  int axis[3] = {0, 1, 2};  // 0-based coordinates of the tape searched
  std::vector<double> at;   // every other coordinate's value (a frame of a 4-D model)
  std::vector<double> s_in; // initial s[] (empty: zeros)
  // The search stops subdividing at cells of (search box size) / 2^depth along each
  // axis; the result is tight to about one such cell, or to `rel_tolerance` of the found
  // box's size, whichever is smaller (the search refines near the found box's faces).
  int depth = 10;
  double rel_tolerance = 1e-3;
  int threads = 0;  // 0: all cores (an arena of the search's own)
  const std::atomic<bool>* cancel = nullptr;  // set: find_bounds throws hfx::Cancelled
};

struct Bounds {
  enum Status {
    Found,      // lo/hi: a box that contains every point of the search box where F >= 0
    Empty,      // F < 0 everywhere in the search box (proved by intervals)
    Unbounded,  // the object may reach the search box's faces (or intervals cannot bound
                // F there: loops, calls without interval forms): give a box by hand
  };
  Status status = Empty;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  long cells = 0;  // octree cells evaluated with intervals
  // One line for users: "bounds: x -1.02..1.02, y ..., z ... (found by interval culling)".
  std::string describe() const;
};

Bounds find_bounds(const std::shared_ptr<const Tape>& tape, const BoundsRequest& request);

}  // namespace hfx
