// resolve_region: the box and grid a host samples (see region.h for the steps).
#include "hfx/region.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>

namespace hfx {
namespace {

// Replaces every {name} in `text` by value(name); unknown names stay as they are.
template <class F>
std::string fill(const std::string& text, F value) {
  std::string out;
  size_t i = 0;
  while (i < text.size()) {
    size_t open = text.find('{', i), close = open == std::string::npos ? open : text.find('}', open);
    if (close == std::string::npos) {
      out += text.substr(i);
      break;
    }
    out += text.substr(i, open - i);
    std::string name = text.substr(open + 1, close - open - 1);
    std::optional<std::string> v = value(name);
    out += v ? *v : text.substr(open, close - open + 1);
    i = close + 1;
  }
  return out;
}

std::string message(const RegionRequest& req, const std::string& text, std::size_t frame) {
  return fill(text, [&](const std::string& name) -> std::optional<std::string> {
    if (name == "object") return req.object;
    if (name == "frame") return frame < req.frame_labels.size() ? req.frame_labels[frame] : std::string();
    return std::nullopt;
  });
}

bool valid_box(const std::array<double, 6>& b) {
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(b[a]) || !std::isfinite(b[a + 3]) || !(b[a] < b[a + 3])) return false;
  return true;
}

// The union of the bounds found at every frame (req.at alone without frames); an object
// intervals cannot bound stops the search (the fallback box, or the error), one empty at
// every frame is the error.
Bounds search_frames(const std::shared_ptr<const Tape>& tape, const RegionRequest& req, std::size_t& frames_searched) {
  const std::vector<std::vector<double>> one = {req.at};
  const std::vector<std::vector<double>>& frames = req.frames.empty() ? one : req.frames;
  Bounds found;
  found.status = Bounds::Empty;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    BoundsRequest br = req.search;
    br.at = frames[f];
    br.threads = req.threads;
    Bounds b = find_bounds(tape, br);
    ++frames_searched;
    if (req.on_bounds) req.on_bounds(f, b);
    if (b.status == Bounds::Unbounded) {
      if (!req.fallback) throw RegionError(RegionError::Unbounded, message(req, req.messages.unbounded, f));
      found = b;
      break;
    }
    if (b.status == Bounds::Empty) continue;
    if (found.status == Bounds::Empty) {
      found = b;
    } else {
      for (int a = 0; a < 3; ++a)
        found.lo[a] = std::min(found.lo[a], b.lo[a]), found.hi[a] = std::max(found.hi[a], b.hi[a]);
    }
  }
  if (found.status == Bounds::Empty)
    throw RegionError(RegionError::Empty, message(req, req.messages.empty, frames.size()));
  return found;
}

}  // namespace

BoxRequest Region::box() const {
  BoxRequest b;
  b.nx = n[0], b.ny = n[1], b.nz = n[2];
  b.x0 = origin[0], b.y0 = origin[1], b.z0 = origin[2];
  b.h = h;
  return b;
}

Region resolve_region(const std::shared_ptr<const Tape>& tape, const RegionRequest& req) {
  if (req.voxel_size && req.res) throw RegionError(RegionError::BadRequest, "give a voxel size or a resolution, not both");
  if (req.voxel_size && !(std::isfinite(*req.voxel_size) && *req.voxel_size > 0))
    throw RegionError(RegionError::BadRequest, "the voxel size must be a positive number");
  if (req.res && *req.res < 1) throw RegionError(RegionError::BadRequest, "the resolution must be at least 1 voxel");
  if (req.grid_pad_cells < 0 || !(req.widen_cells >= 0))
    throw RegionError(RegionError::BadRequest, "grid_pad_cells and widen_cells must not be negative");
  if (req.box && !valid_box(*req.box))
    throw RegionError(RegionError::BadRequest, "the box needs finite x0 < x1, y0 < y1 and z0 < z1");

  Region r;
  // 1. The box.
  if (req.box) {
    r.source = Region::Given;
    for (int a = 0; a < 3; ++a) r.lo[a] = (*req.box)[a], r.hi[a] = (*req.box)[a + 3];
    char buf[256];
    std::snprintf(buf, sizeof buf, "box: x %.6g..%.6g, y %.6g..%.6g, z %.6g..%.6g (given)", r.lo[0], r.hi[0], r.lo[1],
                  r.hi[1], r.lo[2], r.hi[2]);
    r.description = buf;
  } else {
    const Bounds found = search_frames(tape, req, r.frames_searched);
    r.bounds = found;
    if (found.status == Bounds::Unbounded) {
      r.source = Region::Fallback;
      for (int a = 0; a < 3; ++a) r.lo[a] = (*req.fallback)[a], r.hi[a] = (*req.fallback)[a + 3];
      r.description = "box: intervals cannot bound the object; the fallback box";
    } else {
      r.source = Region::Found;
      r.description = found.describe();
      for (int a = 0; a < 3; ++a) {
        r.lo[a] = found.lo[a], r.hi[a] = found.hi[a];
        // 2. A flat object (a plane's slab) gets some extent; then the margins.
        if (req.flat_margin > 0 && !(r.hi[a] > r.lo[a])) r.lo[a] -= req.flat_margin, r.hi[a] += req.flat_margin;
        if (req.margin_rel > 0 || req.margin_min > 0) {
          double m = std::max(req.margin_rel * (r.hi[a] - r.lo[a]), req.margin_min);
          r.lo[a] -= m, r.hi[a] += m;
        }
      }
    }
  }
  if (!req.voxel_size && !req.res) return r;

  // 3. The voxel size.
  const double longest = std::max({r.hi[0] - r.lo[0], r.hi[1] - r.lo[1], r.hi[2] - r.lo[2]});
  const double h = req.voxel_size ? *req.voxel_size : longest / *req.res;
  // 4. Widening of a found box.
  if (r.source == Region::Found && req.widen_cells > 0) {
    const double pad = req.widen_cells * h;
    for (int a = 0; a < 3; ++a) r.lo[a] -= pad, r.hi[a] += pad;
  }
  // 5. The points.
  const int pad = req.grid_pad_cells;
  for (int a = 0; a < 3; ++a) {
    double points = std::ceil((r.hi[a] - r.lo[a]) / h - 1e-9) + 1 + 2 * pad;
    if (!(points <= static_cast<double>(req.max_points_per_axis))) {
      // Numbers as people write them: "1e-09", "2014160166", "2.01e+300" (never "0.000000").
      auto number = [](double v, const char* format) {
        char buf[64];
        std::snprintf(buf, sizeof buf, format, v);
        return std::string(buf);
      };
      const std::string count = !std::isfinite(points) ? std::string("too many")
                                : points < 1e15        ? number(points, "%.0f")
                                                       : number(points, "%.3g");
      std::string text = fill(req.messages.too_many_points, [&](const std::string& name) -> std::optional<std::string> {
        if (name == "h") return number(h, "%.6g");
        if (name == "points" || name == "whole_points") return count;
        if (name == "axis") return std::string(1, "xyz"[a]);
        if (name == "axis_number") return std::to_string(a + 1);
        return std::nullopt;
      });
      throw RegionError(RegionError::TooManyPoints, message(req, text, 0));
    }
    r.n[a] = static_cast<int>(points);
    r.origin[a] = r.lo[a] - pad * h;
  }
  r.h = h;
  r.has_grid = true;
  return r;
}

}  // namespace hfx
