// The C API's meshes and painting: hfx_make_mesh, hfx_paint_points and hfx_paint_file over
// hfx::mesh::make_mesh and hfx::mesh::paint (mesh/make_mesh.h), the calls hfx mesh and
// hfx paint make.
#include <algorithm>
#include <stdexcept>
#include <cmath>
#include <array>

#include "capi_internal.h"
#include "hfx/mesh/make_mesh.h"

struct hfx_mesh {
  hfx::mesh::Mesh mesh;
  std::vector<uint32_t> triangles;  // made on first use
  bool triangulated = false;
};

namespace {

std::vector<double> coordinates(const hfx_evaluator* e, const double* at, int at_count) {
  std::vector<double> v(static_cast<size_t>(e->x_dim), 0.0);
  for (int i = 0; i < at_count && i < e->x_dim; ++i) {
    if (!std::isfinite(at[i])) throw std::invalid_argument("at[" + std::to_string(i) + "] is not a finite number");
    v[i] = at[i];
  }
  return v;
}

// The colour map: three indices, the default (s1..s3 when there are three attributes or
// more), or none; plus an opacity.
hfx::mesh::ColorMap color_map(const hfx_evaluator* e, const int color[3], int opacity) {
  hfx::mesh::ColorMap map;
  if (color[0] >= 0) {
    for (int c = 0; c < 3; ++c) {
      if (color[c] < 0 || color[c] >= e->s_dim)
        throw std::invalid_argument("color: s" + std::to_string(color[c] + 1) + " is not an attribute of object '" +
                                    e->object_name + "' (it has s[" + std::to_string(e->s_dim) + "])");
      map.color.push_back(color[c]);
    }
  } else if (color[0] == -1 && e->s_dim >= 3) {
    map.color = {0, 1, 2};
  }
  if (opacity >= 0) {
    if (opacity >= e->s_dim)
      throw std::invalid_argument("opacity: s" + std::to_string(opacity + 1) + " is not an attribute of object '" +
                                  e->object_name + "'");
    map.opacity = opacity;
  }
  return map;
}

hfx::mesh::MeshColors colors_of(const hfx_evaluator* e, const int color[3], int opacity, const char* from,
                                const char* to, const char* config, int float_colors) {
  hfx::mesh::MeshColors c;
  c.map = color_map(e, color, opacity);
  c.colorspace = from ? from : e->declared_colorspace;
  if (to) c.target_colorspace = to;
  if (config) c.ocio_config = config;
  c.color_type = float_colors ? hfx::mesh::ColorType::Float : hfx::mesh::ColorType::UChar;
  return c;
}

}  // namespace

extern "C" {

void hfx_mesh_options_init(hfx_mesh_options* o) {
  if (!o) return;
  std::memset(static_cast<void*>(o), 0, sizeof *o);
  o->size = sizeof *o;
  o->res = 128;
  o->project = 1;
  o->color[0] = o->color[1] = o->color[2] = -1;
  o->opacity = -1;
}

int hfx_make_mesh(hfx_evaluator* e, const char* path, const hfx_mesh_options* options, hfx_mesh** mesh,
                  const hfx_run* run) {
  hfx::capi::RunProgress rp(run);
  if (mesh) *mesh = nullptr;
  try {
    if (!e) return rp.fail(HFX_INVALID, "hfx_make_mesh: no evaluator (NULL)");
    if ((!path || !*path) && !mesh)
      return rp.fail(HFX_INVALID, "hfx_make_mesh: give a path to write, or mesh to receive the arrays (or both)");
    const hfx_mesh_options o = hfx::capi::read_options(options, hfx_mesh_options_init);
    if (o.at_count < 0 || (o.at_count > 0 && !o.at)) return rp.fail(HFX_INVALID, "hfx_make_mesh: at_count > 0 needs at");
    hfx::mesh::MeshJob job;
    job.tape = hfx::capi::tape_in(e, o.ocio_config, o.colorspace);
    job.object = e->object_name;
    job.at = coordinates(e, o.at, o.at_count);
    if (o.has_box) job.box = std::array<double, 6>{o.box[0], o.box[1], o.box[2], o.box[3], o.box[4], o.box[5]};
    if (!std::isfinite(o.voxel_size) || !std::isfinite(o.adaptivity))
      return rp.fail(HFX_INVALID, "hfx_make_mesh: voxel_size and adaptivity must be finite numbers");
    if (o.voxel_size > 0) job.voxel_size = o.voxel_size;
    job.res = o.res;
    job.polygonize.adaptivity = o.adaptivity;
    job.project = o.project != 0;
    job.colors = colors_of(e, o.color, o.opacity, o.colorspace, o.target_colorspace, o.ocio_config, o.float_colors);
    job.output = path ? path : "";
    job.space_check = o.no_space_check == 0;
    if (!(o.max_memory >= 0) || o.max_memory > 1.8e19)
      return rp.fail(HFX_INVALID, "hfx_make_mesh: max_memory must be 0 (the default) or a number of bytes");
    job.max_memory = static_cast<uint64_t>(o.max_memory);
    job.threads = rp.threads();
    job.progress = rp.progress();
    hfx::mesh::MeshOutput out = hfx::mesh::make_mesh(job);
    if (mesh) {
      auto m = std::make_unique<hfx_mesh>();
      m->mesh = std::move(out.mesh);
      *mesh = m.release();
    }
    return HFX_OK;
  } catch (...) {
    return rp.fail_current();
  }
}

void hfx_mesh_free(hfx_mesh* m) { delete m; }
size_t hfx_mesh_point_count(const hfx_mesh* m) { return m ? m->mesh.points.size() : 0; }
const float* hfx_mesh_points(const hfx_mesh* m) { return m && !m->mesh.points.empty() ? m->mesh.points[0].data() : nullptr; }
size_t hfx_mesh_face_count(const hfx_mesh* m) { return m ? m->mesh.face_count() : 0; }
const uint32_t* hfx_mesh_face_starts(const hfx_mesh* m) { return m ? m->mesh.face_starts.data() : nullptr; }
const uint32_t* hfx_mesh_face_vertices(const hfx_mesh* m) { return m ? m->mesh.face_vertices.data() : nullptr; }
int hfx_mesh_color_channels(const hfx_mesh* m) { return m ? m->mesh.color_channels : 0; }
const float* hfx_mesh_colors(const hfx_mesh* m) { return m && !m->mesh.colors.empty() ? m->mesh.colors.data() : nullptr; }

static void triangulate(hfx_mesh* m) {
  if (m->triangulated) return;
  const hfx::mesh::Mesh& g = m->mesh;
  for (size_t f = 0; f < g.face_count(); ++f) {
    auto v = g.face(f);
    for (size_t k = 1; k + 1 < v.size(); ++k) m->triangles.insert(m->triangles.end(), {v[0], v[k], v[k + 1]});
  }
  m->triangulated = true;
}

size_t hfx_mesh_triangle_count(const hfx_mesh* m) {
  if (!m) return 0;
  try {
    triangulate(const_cast<hfx_mesh*>(m));
  } catch (...) {
    return 0;
  }
  return m->triangles.size() / 3;
}

const uint32_t* hfx_mesh_triangles(const hfx_mesh* m) {
  if (!m || hfx_mesh_triangle_count(m) == 0) return nullptr;
  return m->triangles.data();
}

void hfx_paint_options_init(hfx_paint_options* o) {
  if (!o) return;
  std::memset(static_cast<void*>(o), 0, sizeof *o);
  o->size = sizeof *o;
  o->color[0] = o->color[1] = o->color[2] = -1;
  o->opacity = -1;
}

static int paint(hfx_evaluator* e, hfx::mesh::PaintJob& job, const hfx_paint_options& o, long* errors,
                 const hfx::capi::RunProgress& rp, hfx::mesh::PaintOutput* out) {
  job.tape = hfx::capi::tape_in(e, o.ocio_config, o.colorspace);
  job.object = e->object_name;
  job.at = coordinates(e, o.at, o.at_count);
  job.s_in = e->s_init;
  if (o.has_transform) {
    std::array<double, 12> t;
    std::copy(o.transform, o.transform + 12, t.begin());
    for (double v : t)
      if (!std::isfinite(v)) throw std::invalid_argument("hfx_paint_options.transform must be finite numbers");
    job.transform = t;
  }
  job.colors = colors_of(e, o.color, o.opacity, o.colorspace, o.target_colorspace, o.ocio_config, o.float_colors);
  if (job.colors.map.empty())
    throw std::invalid_argument("painting needs a colour (three attributes) or an opacity; object '" +
                                e->object_name + "' has s[" + std::to_string(e->s_dim) + "]");
  job.threads = rp.threads();
  job.progress = rp.progress();
  *out = hfx::mesh::paint(std::move(job));
  if (errors) *errors = out->paint.errors;
  if (out->paint.errors)
    rp.fail(HFX_OK, hfx::runtime_error_text(*e->tape, out->paint.first_error, out->paint.first_error_loc));
  return HFX_OK;
}

int hfx_paint_points(hfx_evaluator* e, size_t n, const double* points, const hfx_paint_options* options, float* colors,
                     int* channels, long* errors, const hfx_run* run) {
  hfx::capi::RunProgress rp(run);
  try {
    if (!e || (n > 0 && (!points || !colors)))
      return rp.fail(HFX_INVALID, "hfx_paint_points: the evaluator, points and colors must be given");
    const hfx_paint_options o = hfx::capi::read_options(options, hfx_paint_options_init);
    if (o.at_count < 0 || (o.at_count > 0 && !o.at)) return rp.fail(HFX_INVALID, "hfx_paint_points: at_count > 0 needs at");
    hfx::mesh::PaintJob job;
    job.mesh.points.resize(n);
    for (size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) job.mesh.points[i][c] = static_cast<float>(points[i * 3 + c]);
    hfx::mesh::PaintOutput out;
    paint(e, job, o, errors, rp, &out);
    if (channels) *channels = out.mesh.color_channels;
    std::copy(out.mesh.colors.begin(), out.mesh.colors.end(), colors);
    return HFX_OK;
  } catch (...) {
    return rp.fail_current();
  }
}

int hfx_paint_file(hfx_evaluator* e, const char* input, const char* output, const hfx_paint_options* options,
                   long* errors, const hfx_run* run) {
  hfx::capi::RunProgress rp(run);
  try {
    if (!e || !input || !*input || !output || !*output)
      return rp.fail(HFX_INVALID, "hfx_paint_file: the evaluator, input and output must be given");
    const hfx_paint_options o = hfx::capi::read_options(options, hfx_paint_options_init);
    hfx::mesh::PaintJob job;
    job.input = input;
    job.output = output;
    hfx::mesh::PaintOutput out;
    return paint(e, job, o, errors, rp, &out);
  } catch (...) {
    return rp.fail_current();
  }
}

}  // extern "C"
