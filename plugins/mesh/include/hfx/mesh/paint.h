// Colouring a mesh from a model's attributes: s[] is evaluated at every vertex (batch
// evaluator, double precision, TBB threads), mapped to RGB(A) by --map, and converted from
// the model's colour space to the file's by the colour module. Used by `hfx mesh` (the
// vertices of the extracted surface) and `hfx paint` (any mesh: the paper's Fig. 9).
//
//   hfx::mesh::PaintRequest req;
//   req.map = hfx::mesh::parse_color_map({"s1,s2,s3=color"}, tape->s_dim);
//   req.at.assign(tape->x_dim, 0.0);
//   auto config = hfx::color::Config::load();
//   hfx::color::Converter to_srgb = config.converter("sRGB", "sRGB");
//   req.converter = &to_srgb;
//   hfx::mesh::PaintResult r = hfx::mesh::paint_vertices(tape, mesh, req);   // mesh.colors set
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hfx/color.h"
#include "hfx/mesh/mesh.h"
#include "hfx/progress.h"
#include "hfx/source.h"
#include "hfx/tape.h"

namespace hfx::mesh {

// Which attributes become the vertex colour: `--map s1,s2,s3=color` (RGB), `--map s1=color`
// (grey), `--map s4=opacity` (alpha; `alpha` is a synonym). Indices are 0-based here.
struct ColorMap {
  std::vector<int> color;  // 3 (RGB) or 1 (grey) attribute indices; empty: no colour
  int opacity = -1;        // attribute index of the alpha channel, -1: none
  bool empty() const { return color.empty() && opacity < 0; }
  int channels() const { return empty() ? 0 : (opacity >= 0 ? 4 : 3); }
};

// The --map values (each "sI[,sJ,sK]=color|opacity|alpha", indices 1..s_dim). With none, the
// default: s1,s2,s3 as RGB when the object has at least three attributes, else no colour.
// Throws std::invalid_argument with a message for the user (a usage error: bad syntax, an
// unknown target, an index out of 1..s_dim, a --map on an object without s[]).
ColorMap parse_color_map(const std::vector<std::string>& maps, int s_dim, const std::string& object_name);

// Magenta, the colour of vertices whose evaluation raised a runtime error (as in hfx slice).
inline constexpr float kErrorColor[3] = {1.0f, 0.0f, 1.0f};

struct PaintRequest {
  ColorMap map;
  std::vector<double> at;    // the value of every coordinate; the first three come from the points
  std::vector<double> s_in;  // initial s[] (empty: zeros)
  // Mesh point p is evaluated at model point M p + t (row-major 3x4 [M | t]); none: identity.
  std::optional<std::array<double, 12>> transform;
  // From the model's colour space to the file's; nullptr: the numbers are written as they are.
  const hfx::color::Converter* converter = nullptr;
  // > 0: a vertex on or outside the surface (F <= 0) whose attributes differ from those just
  // inside takes the inside's — of the point reached by Newton steps along F's gradient
  // towards `inset` inside, until F > 0 — so that models that compute s[] only where F > 0
  // (the paper's Fig. 8) colour their surface; where s[] is continuous the vertex keeps its
  // own values. hfx mesh: a thousandth of a voxel (the polygoniser's vertices lie on F = 0).
  // 0: every vertex's own values (hfx paint's default: any mesh).
  double inset = 0;
  // The farthest a vertex may be from the surface for the inside point to be looked for
  // (beyond it, a step of more than 4 * inset + this is refused): hfx mesh, a voxel.
  double max_inset_move = 0;
  int threads = 0;  // N: an arena of N threads of the call's own; 0: the caller's arena
  // ("painting", fraction of the vertices); the cancel flag is checked before every batch of
  // vertices and every 64k colour conversions: hfx::Cancelled, the colours unfinished.
  Progress progress;
};

struct PaintResult {
  long errors = 0;          // vertices whose evaluation raised a runtime error (painted magenta)
  long clamped = 0;         // vertices with a converted channel outside 0..1 (before any clamping)
  std::string first_error;  // the message of the first such vertex (in vertex order)
  SourceLoc first_error_loc;
  double eval_ms = 0;  // evaluation and colour conversion
};

// Sets mesh.colors (map.channels() per vertex; nothing when the map is empty). The tape
// needs x_dim >= 3. Colours are finite: a non-finite attribute value counts as an error.
PaintResult paint_vertices(const std::shared_ptr<const Tape>& tape, Mesh& mesh, const PaintRequest& request);

}  // namespace hfx::mesh
