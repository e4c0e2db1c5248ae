// paint.h: attributes at mesh vertices -> RGB(A), in parallel blocks of one batch each.
#include "hfx/mesh/paint.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "hfx/batch.h"
#include "hfx/eval.h"
#include "progress_meter.h"

namespace hfx::mesh {

namespace {

// "s3" -> 2 (0-based), checked against s_dim.
int attribute_index(const std::string& word, const std::string& spec, int s_dim) {
  std::string w = word;
  if (w.size() < 2 || (w[0] != 's' && w[0] != 'S') ||
      !std::all_of(w.begin() + 1, w.end(), [](unsigned char c) { return std::isdigit(c); }) || w.size() > 8)
    throw std::invalid_argument("--map: '" + spec + "': '" + word +
                                "' is not an attribute; write s1, s2, ... (e.g. --map s1,s2,s3=color)");
  int i = std::stoi(w.substr(1));
  if (i < 1 || i > s_dim)
    throw std::invalid_argument("--map: '" + spec + "': " + word + " does not exist; the object has s[" +
                                std::to_string(s_dim) + "] (s1..s" + std::to_string(s_dim) + ")");
  return i - 1;
}

}  // namespace

ColorMap parse_color_map(const std::vector<std::string>& maps, int s_dim, const std::string& object_name) {
  ColorMap map;
  if (maps.empty()) {
    if (s_dim >= 3) map.color = {0, 1, 2};
    return map;
  }
  if (s_dim == 0)
    throw std::invalid_argument("--map: object '" + object_name +
                                "' declares no s[] attributes to map; drop --map (the mesh gets no colours)");
  for (const std::string& spec : maps) {
    size_t eq = spec.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("--map: '" + spec + "' needs a target: sI,sJ,sK=color or sI=opacity");
    std::string target = spec.substr(eq + 1);
    std::transform(target.begin(), target.end(), target.begin(), [](unsigned char c) { return std::tolower(c); });
    std::vector<int> indices;
    size_t start = 0;
    const std::string list = spec.substr(0, eq);
    while (true) {
      size_t comma = list.find(',', start);
      indices.push_back(
          attribute_index(list.substr(start, comma == std::string::npos ? comma : comma - start), spec, s_dim));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (target == "color" || target == "colour") {
      if (indices.size() != 3 && indices.size() != 1)
        throw std::invalid_argument("--map: '" + spec + "': a colour takes three attributes (RGB) or one (grey)");
      if (!map.color.empty()) throw std::invalid_argument("--map: the colour is mapped twice ('" + spec + "')");
      map.color = indices;
    } else if (target == "opacity" || target == "alpha") {
      if (indices.size() != 1) throw std::invalid_argument("--map: '" + spec + "': opacity takes one attribute");
      if (map.opacity >= 0) throw std::invalid_argument("--map: the opacity is mapped twice ('" + spec + "')");
      map.opacity = indices[0];
    } else {
      throw std::invalid_argument("--map: '" + spec + "': mesh files carry 'color' and 'opacity' only (got '" +
                                  spec.substr(eq + 1) + "'); bake other attributes to grids with hfx vdb");
    }
  }
  return map;
}

namespace {

// The vertices evaluated in blocks of one batch on the threads; their mapped colours (before
// the colour conversion), opacities and failures, and the first failure in vertex order.
class VertexPainter {
 public:
  VertexPainter(const std::shared_ptr<const Tape>& tape, Mesh& mesh, const PaintRequest& req)
      : tape_(tape), mesh_(mesh), req_(req), n_(mesh.points.size()), sd_(tape->s_dim), xd_(tape->x_dim),
        channels_(req.map.channels()), rgb(n_ * 3, 0.0f), failed(n_, 0), workers_([&] { return Worker(tape); }) {}

  void run(detail::ProgressMeter& meter) {
    const size_t blocks = (n_ + kBlock - 1) / kBlock;
    auto run_all = [&] {
      tbb::parallel_for(size_t(0), blocks, [&](size_t b) {
        req_.progress.check();
        meter.add(double(run_block(b)));
      });
    };
    if (req_.threads > 0) tbb::task_arena(req_.threads).execute(run_all);
    else run_all();
  }

  // The first failure's message and place: as the scalar evaluator finds it for a
  // non-finite F or s[], as the batch reports it for a runtime error.
  void first_error(PaintResult& result) const {
    if (first_index_ == SIZE_MAX) return;
    if (first_code_ == kBatchOk) {
      result.first_error = "an attribute is not a finite number";
    } else if (first_code_ == kBatchNaN) {
      std::vector<double> s_in(size_t(sd_), 0.0);
      for (int k = 0; k < sd_ && k < int(req_.s_in.size()); ++k) s_in[k] = req_.s_in[k];
      RuntimeError e = ScalarEvaluator(tape_).nonfinite_error(first_x_.data(), s_in.data());
      result.first_error =
          e.message.empty() ? std::string(first_message_ ? first_message_ : "the value is not finite") : e.message;
      result.first_error_loc = e.loc;
    } else if (!first_message_) {
      result.first_error = "the value is not a number (NaN)";
    } else {
      result.first_error = first_message_;
      result.first_error_loc = batch_error_location(*tape_, first_code_);
    }
  }

  long errors() const { return errors_.load(); }

 private:
  static constexpr size_t kBlock = BatchEvaluator<double>::kLanes;
  struct Worker {
    BatchEvaluator<double> eval;
    std::vector<double> x, s, s_in, f;
    std::vector<int32_t> codes;
    std::vector<const char*> messages;
    std::vector<double> gx, gf;  // take_inside_attributes' points and values
    std::vector<int32_t> gcodes;
    explicit Worker(const std::shared_ptr<const Tape>& t) : eval(t) {}
  };

  // Block b's vertices (transformed to model space, x[4..] from --at) evaluated; returns
  // the number of vertices.
  size_t run_block(size_t b) {
    Worker& w = workers_.local();
    const size_t lo = b * kBlock, m = std::min(kBlock, n_ - lo);
    w.x.resize(size_t(xd_) * kBlock);
    w.s.resize(size_t(sd_) * kBlock);
    w.f.resize(kBlock);
    w.codes.resize(kBlock);
    w.messages.resize(kBlock);
    std::vector<const double*> xs(xd_);
    std::vector<double*> ss(sd_);
    std::vector<const double*> sin(sd_);
    for (int k = 0; k < xd_; ++k) xs[k] = w.x.data() + size_t(k) * kBlock;
    for (int k = 0; k < sd_; ++k) ss[k] = w.s.data() + size_t(k) * kBlock;
    if (!req_.s_in.empty()) {
      w.s_in.resize(size_t(sd_) * kBlock);
      for (int k = 0; k < sd_; ++k) {
        std::fill_n(w.s_in.data() + size_t(k) * kBlock, m, k < int(req_.s_in.size()) ? req_.s_in[k] : 0.0);
        sin[k] = w.s_in.data() + size_t(k) * kBlock;
      }
    }
    for (size_t i = 0; i < m; ++i) {
      const auto& p = mesh_.points[lo + i];
      double q[3] = {p[0], p[1], p[2]};
      if (req_.transform) {
        const auto& t = *req_.transform;
        for (int r = 0; r < 3; ++r) q[r] = t[r * 4] * p[0] + t[r * 4 + 1] * p[1] + t[r * 4 + 2] * p[2] + t[r * 4 + 3];
      }
      for (int k = 0; k < xd_; ++k)
        w.x[size_t(k) * kBlock + i] = k < 3 ? q[k] : (k < int(req_.at.size()) ? req_.at[k] : 0.0);
    }
    w.eval.eval(m, xs.data(), req_.s_in.empty() ? nullptr : sin.data(), w.f.data(), ss.data(), w.codes.data(),
                w.messages.data());
    if (req_.inset > 0 && sd_ > 0) take_inside_attributes(w, m);
    long block_errors = 0;
    for (size_t i = 0; i < m; ++i) {
      const size_t v = lo + i;
      bool bad = w.codes[i] != kBatchOk;
      float c[4] = {0, 0, 0, 1};
      if (!bad) {
        auto attr = [&](int a) { return w.s[size_t(a) * kBlock + i]; };
        if (req_.map.color.size() == 3)
          for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(attr(req_.map.color[k]));
        else if (req_.map.color.size() == 1)
          c[0] = c[1] = c[2] = static_cast<float>(attr(req_.map.color[0]));
        if (req_.map.opacity >= 0) c[3] = static_cast<float>(attr(req_.map.opacity));
        for (float x : c) bad = bad || !std::isfinite(x);
      }
      if (bad) {
        failed[v] = 1;
        ++block_errors;
        note_failure(v, w.codes[i], w.messages[i], w, i);
        continue;
      }
      for (int k = 0; k < 3; ++k) rgb[v * 3 + k] = c[k];
      if (channels_ == 4) mesh_.colors[v * 4 + 3] = c[3];
    }
    errors_ += block_errors;
    return m;
  }

  // Vertices on or outside the surface (F <= 0) whose attributes differ from those just
  // inside take the inside's: a model that computes s[] only where F > 0 (the paper's Fig. 8)
  // colours its surface, and a model whose s[] is continuous there keeps the vertex's own
  // values exactly ("differ": by more than 1e-3 (1 + |s|), far more than a continuous
  // attribute changes over the step, far less than a jump at the surface). The inside point: Newton steps along F's gradient (forward differences)
  // towards F = inset * |grad F|, at most four, until F > 0; where that fails, the vertex.
  void take_inside_attributes(Worker& w, size_t m) {
    std::vector<size_t> cand;  // lanes on or outside the surface
    for (size_t i = 0; i < m; ++i)
      if (w.codes[i] == kBatchOk && !(w.f[i] > 0)) cand.push_back(i);
    if (cand.empty()) return;
    const size_t nc = cand.size();
    // q: the candidates' points, one column per coordinate.
    std::vector<double> q(size_t(xd_) * nc);
    for (int k = 0; k < xd_; ++k)
      for (size_t j = 0; j < nc; ++j) q[size_t(k) * nc + j] = w.x[size_t(k) * kBlock + cand[j]];
    std::vector<uint8_t> inside(nc, 0);
    std::vector<size_t> live(nc);
    for (size_t j = 0; j < nc; ++j) live[j] = j;
    const double d = req_.inset * 1e-3;  // forward-difference step
    for (int it = 0; it < 5 && !live.empty(); ++it) {
      const size_t n4 = 4 * live.size();
      w.gx.resize(size_t(xd_) * n4);
      w.gf.resize(n4);
      w.gcodes.resize(n4);
      std::vector<const double*> xs(xd_);
      for (int k = 0; k < xd_; ++k) {
        xs[k] = w.gx.data() + size_t(k) * n4;
        for (size_t l = 0; l < live.size(); ++l)
          for (int c = 0; c < 4; ++c) w.gx[size_t(k) * n4 + 4 * l + c] = q[size_t(k) * nc + live[l]] + (c == k + 1 ? d : 0.0);
      }
      w.eval.eval(n4, xs.data(), nullptr, w.gf.data(), nullptr, w.gcodes.data());
      size_t kept = 0;
      for (size_t l = 0; l < live.size(); ++l) {
        const size_t j = live[l];
        const double* f = &w.gf[4 * l];
        bool ok = true;
        for (int c = 0; c < 4; ++c) ok = ok && w.gcodes[4 * l + c] == kBatchOk && std::isfinite(f[c]);
        if (!ok) continue;
        if (f[0] > 0) {
          inside[j] = 1;
          continue;
        }
        if (it == 4) continue;
        const double g[3] = {(f[1] - f[0]) / d, (f[2] - f[0]) / d, (f[3] - f[0]) / d};
        const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        if (!(len > 0) || !std::isfinite(len)) continue;
        const double move = req_.inset - f[0] / len;  // along the unit gradient, towards F > 0
        if (!std::isfinite(move) || move > 4 * req_.inset + req_.max_inset_move) continue;
        for (int k = 0; k < 3; ++k) q[size_t(k) * nc + j] += move * g[k] / len;
        live[kept++] = j;
      }
      live.resize(kept);
    }
    // The attributes at the inside points, compared with the vertices' own.
    std::vector<size_t> in;
    for (size_t j = 0; j < nc; ++j)
      if (inside[j]) in.push_back(j);
    if (in.empty()) return;
    const size_t ni = in.size();
    std::vector<double> qx(size_t(xd_) * ni), qf(ni), qs(size_t(sd_) * ni), qsin;
    std::vector<int32_t> qcodes(ni);
    std::vector<const double*> xs(xd_), sin_ptr;
    std::vector<double*> ss(sd_);
    for (int k = 0; k < xd_; ++k) {
      xs[k] = qx.data() + size_t(k) * ni;
      for (size_t l = 0; l < ni; ++l) qx[size_t(k) * ni + l] = q[size_t(k) * nc + in[l]];
    }
    for (int k = 0; k < sd_; ++k) ss[k] = qs.data() + size_t(k) * ni;
    if (!req_.s_in.empty()) {
      qsin.resize(size_t(sd_) * ni);
      sin_ptr.resize(sd_);
      for (int k = 0; k < sd_; ++k) {
        std::fill_n(qsin.data() + size_t(k) * ni, ni, k < int(req_.s_in.size()) ? req_.s_in[k] : 0.0);
        sin_ptr[k] = qsin.data() + size_t(k) * ni;
      }
    }
    w.eval.eval(ni, xs.data(), req_.s_in.empty() ? nullptr : sin_ptr.data(), qf.data(), ss.data(), qcodes.data());
    for (size_t l = 0; l < ni; ++l) {
      if (qcodes[l] != kBatchOk) continue;
      const size_t i = cand[in[l]];
      bool differs = false;
      for (int k = 0; k < sd_; ++k) {
        const double a = w.s[size_t(k) * kBlock + i], b = qs[size_t(k) * ni + l];
        differs = differs || !(std::fabs(a - b) <= 1e-3 * (1 + std::fabs(b)));
      }
      if (!differs) continue;
      for (int k = 0; k < sd_; ++k) w.s[size_t(k) * kBlock + i] = qs[size_t(k) * ni + l];
    }
  }

  void note_failure(size_t v, int32_t code, const char* message, const Worker& w, size_t lane) {
    std::lock_guard<std::mutex> lock(first_mutex_);
    if (v >= first_index_) return;
    first_index_ = v;
    first_message_ = code == kBatchOk ? nullptr : message;
    first_code_ = code;
    first_x_.resize(size_t(xd_));
    for (int k = 0; k < xd_; ++k) first_x_[k] = w.x[size_t(k) * kBlock + lane];
  }

  const std::shared_ptr<const Tape>& tape_;
  Mesh& mesh_;
  const PaintRequest& req_;
  const size_t n_;
  const int sd_, xd_, channels_;

 public:
  std::vector<float> rgb;       // the mapped colour of every vertex, converted later
  std::vector<uint8_t> failed;  // 1: no colour (a runtime error or a non-finite attribute)

 private:
  tbb::enumerable_thread_specific<Worker> workers_;
  std::atomic<long> errors_{0};
  std::mutex first_mutex_;
  size_t first_index_ = SIZE_MAX;
  const char* first_message_ = nullptr;
  int32_t first_code_ = kBatchOk;
  std::vector<double> first_x_;  // its point, for the place of a non-finite value
};

// The converted colours into the mesh (failed vertices in the error colour); returns the
// number of vertices whose colour or opacity lies outside 0..1.
long store_colors(const VertexPainter& painter, Mesh& mesh, int channels) {
  long clamped = 0;
  for (size_t v = 0; v < mesh.points.size(); ++v) {
    float* out = &mesh.colors[v * channels];
    if (painter.failed[v]) {
      std::copy(kErrorColor, kErrorColor + 3, out);
      if (channels == 4) out[3] = 1.0f;
      continue;
    }
    bool outside = false;
    for (int k = 0; k < 3; ++k) {
      float x = painter.rgb[v * 3 + k];
      if (!std::isfinite(x)) x = 0.0f;  // OCIO of a finite colour is finite; kept as a guard
      outside = outside || x < 0.0f || x > 1.0f;
      out[k] = x;
    }
    if (channels == 4) outside = outside || out[3] < 0.0f || out[3] > 1.0f;
    clamped += outside;
  }
  return clamped;
}

}  // namespace

PaintResult paint_vertices(const std::shared_ptr<const Tape>& tape, Mesh& mesh, const PaintRequest& req) {
  PaintResult result;
  const int channels = req.map.channels();
  if (channels == 0) {
    mesh.set_color_channels(0);
    return result;
  }
  if (tape->x_dim < 3)
    throw std::invalid_argument("the object has x[" + std::to_string(tape->x_dim) +
                                "]; painting a mesh needs at least three coordinates");
  auto start = std::chrono::steady_clock::now();
  const size_t n = mesh.points.size();
  mesh.set_color_channels(channels, 0.0f);
  VertexPainter painter(tape, mesh, req);
  // Evaluation is most of the work; the conversion below counts as a tenth.
  detail::ProgressMeter meter(req.progress, "painting", 1.1 * double(n));
  meter.start();
  painter.run(meter);
  if (req.converter && !req.converter->is_noop()) {
    constexpr size_t kChunk = 65536;  // colours per conversion call, between cancel checks
    for (size_t lo = 0; lo < n; lo += kChunk) {
      const size_t m = std::min(kChunk, n - lo);
      req.converter->apply(painter.rgb.data() + 3 * lo, m);
      meter.add(0.1 * double(m));
    }
  }
  meter.finish();
  result.clamped = store_colors(painter, mesh, channels);
  result.errors = painter.errors();
  painter.first_error(result);
  result.eval_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace hfx::mesh
