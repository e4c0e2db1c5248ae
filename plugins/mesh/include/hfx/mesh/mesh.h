// A polygon mesh with optional per-vertex colours: what `hfx mesh` extracts, what `hfx paint`
// reads and colours, and what mesh_io.h reads and writes. Plain data, no library types.
//
//   hfx::mesh::Mesh m;
//   m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
//   m.add_face({0, 1, 2});           // counter-clockwise seen from outside
//   m.set_color_channels(3);         // colours[v*3 + c], 0..1
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <vector>

namespace hfx::mesh {

struct Mesh {
  std::vector<std::array<float, 3>> points;
  // Faces as a flat index list: face f has the vertices face_vertices[face_starts[f] ..
  // face_starts[f+1]). Polygons of any size (triangles and quads from the polygoniser).
  std::vector<uint32_t> face_vertices;
  std::vector<uint32_t> face_starts{0};
  // Per-vertex colour: empty, or points.size() * color_channels floats (RGB or RGBA) in the
  // colour space the writer's caller chose (display sRGB unless stated), nominally 0..1.
  std::vector<float> colors;
  int color_channels = 0;  // 0, 3 or 4

  size_t face_count() const { return face_starts.size() - 1; }
  std::span<const uint32_t> face(size_t f) const {
    return {face_vertices.data() + face_starts[f], face_starts[f + 1] - face_starts[f]};
  }
  void add_face(std::span<const uint32_t> vertices) {
    face_vertices.insert(face_vertices.end(), vertices.begin(), vertices.end());
    face_starts.push_back(static_cast<uint32_t>(face_vertices.size()));
  }
  void add_face(std::initializer_list<uint32_t> vertices) {
    add_face(std::span<const uint32_t>(vertices.begin(), vertices.size()));
  }
  // Resizes `colors` for `channels` per vertex (0 drops the colours), filled with `value`.
  void set_color_channels(int channels, float value = 0.0f) {
    color_channels = channels;
    colors.assign(points.size() * static_cast<size_t>(channels), value);
  }
};

}  // namespace hfx::mesh
