// The 3-D box sampler against brute force (the scalar evaluator at every grid point), and
// its block contract: every point in exactly one block, culled blocks really uniform.
#include <array>
#include <atomic>
#include <map>
#include <filesystem>
#include <mutex>

#include "hfx/batch.h"
#include "hfx/bounds.h"
#include "hfx/sampler.h"
#include "test_util.h"

using namespace hfx;
using namespace hfx::test;

namespace {

enum : uint8_t { kNone = 0, kEvaluated = 1, kEmpty = 2, kFull = 3 };

struct Collected {
  std::vector<float> f, s;
  std::vector<uint8_t> error, kind, hits;
  BoxResult result;
  long blocks = 0;
};

// Gathers the blocks into dense arrays (under a lock: the test also counts overlaps).
Collected collect(const std::shared_ptr<const Tape>& tape, const BoxRequest& r) {
  Collected c;
  const size_t n = size_t(r.nx) * r.ny * r.nz;
  c.f.assign(n, 0);
  c.s.assign(n * tape->s_dim, 0);
  c.error.assign(n, 0);
  c.kind.assign(n, kNone);
  c.hits.assign(n, 0);
  std::mutex m;
  c.result = sample_box(tape, r, [&](const BoxBlock& b) {
    std::lock_guard<std::mutex> lock(m);
    ++c.blocks;
    EXPECT_EQ(b.i0 % kBoxLeaf, 0);
    EXPECT_EQ(b.j0 % kBoxLeaf, 0);
    EXPECT_EQ(b.k0 % kBoxLeaf, 0);
    EXPECT_TRUE(b.ni > 0 && b.nj > 0 && b.nk > 0);
    EXPECT_LE(b.i0 + b.ni, r.nx);
    EXPECT_LE(b.j0 + b.nj, r.ny);
    EXPECT_LE(b.k0 + b.nk, r.nz);
    if (b.kind == BoxBlockKind::Evaluated) {
      EXPECT_TRUE(b.f && b.error);
      EXPECT_TRUE(b.ni <= kBoxLeaf && b.nj <= kBoxLeaf && b.nk <= kBoxLeaf);
    } else {
      EXPECT_TRUE(!b.f && !b.s && !b.error);
    }
    size_t p = 0;
    for (int k = b.k0; k < b.k0 + b.nk; ++k)
      for (int j = b.j0; j < b.j0 + b.nj; ++j)
        for (int i = b.i0; i < b.i0 + b.ni; ++i, ++p) {
          size_t q = (size_t(k) * r.ny + j) * r.nx + i;
          ++c.hits[q];
          if (b.kind == BoxBlockKind::Evaluated) {
            c.kind[q] = kEvaluated;
            c.f[q] = b.f[p];
            c.error[q] = b.error[p];
            if (b.s)
              for (int m2 = 0; m2 < b.s_dim; ++m2) c.s[q * b.s_dim + m2] = b.s[p * b.s_dim + m2];
          } else {
            c.kind[q] = b.kind == BoxBlockKind::Empty ? kEmpty : kFull;
            c.f[q] = b.value;
          }
        }
  });
  return c;
}

// Brute force at every point: errors at the same points, signs agree where |F| > 1e-4,
// values within 1e-4 relative, s[] at inside points, culled blocks uniform.
void check_box(const std::shared_ptr<const Tape>& tape, const BoxRequest& r, const std::string& what) {
  Collected c = collect(tape, r);
  const BoxStats& st = c.result.stats;
  ScalarEvaluator ev(tape);
  // The unpruned float batch at the same float coordinates: where single precision itself
  // strays from the double reference (cancellation in a model), the sampler must match it.
  BatchEvaluator<float> batch(tape);
  std::vector<std::vector<float>> xf(tape->x_dim, std::vector<float>(r.nx));
  std::vector<const float*> xfp;
  for (auto& v : xf) xfp.push_back(v.data());
  std::vector<float> fb(r.nx);
  std::vector<int32_t> eb(r.nx);
  long inside = 0, errors = 0, mismatches = 0, float_strays = 0;
  for (int k = 0; k < r.nz; ++k)
    for (int j = 0; j < r.ny; ++j) {
      for (int i = 0; i < r.nx; ++i) {
        for (int d = 0; d < tape->x_dim; ++d) xf[d][i] = static_cast<float>(d < static_cast<int>(r.at.size()) ? r.at[d] : 0.0);
        xf[r.axis[0]][i] = static_cast<float>(r.x0 + i * r.h);
        xf[r.axis[1]][i] = static_cast<float>(r.y0 + j * r.h);
        xf[r.axis[2]][i] = static_cast<float>(r.z0 + k * r.h);
      }
      batch.eval(r.nx, xfp.data(), nullptr, fb.data(), nullptr, eb.data());
      for (int i = 0; i < r.nx; ++i) {
        size_t q = (size_t(k) * r.ny + j) * r.nx + i;
        ASSERT_EQ(c.hits[q], 1) << what << " point " << i << "," << j << "," << k;
        std::vector<double> x(tape->x_dim);
        for (int d = 0; d < tape->x_dim; ++d) x[d] = d < static_cast<int>(r.at.size()) ? r.at[d] : 0.0;
        x[r.axis[0]] = r.x0 + i * r.h;
        x[r.axis[1]] = r.y0 + j * r.h;
        x[r.axis[2]] = r.z0 + k * r.h;
        std::vector<double> sv(tape->s_dim);
        double f = 0;
        bool ok = ev.eval(x.data(), r.s_in.empty() ? nullptr : r.s_in.data(), &f, sv.data(), nullptr);
        errors += !ok;
        ASSERT_EQ(!ok, c.error[q] != 0) << what << " point " << i << "," << j << "," << k;
        if (!ok) continue;
        inside += f > 0;
        float g = c.f[q];
        if (c.kind[q] == kEmpty) {
          ASSERT_LT(f, 0) << what << " culled-empty block holds an inside point " << i << "," << j << "," << k;
          continue;
        }
        if (c.kind[q] == kFull) {
          ASSERT_GT(f, 0) << what << " culled-full block holds an outside point " << i << "," << j << "," << k;
          continue;
        }
        const double tol = 1e-4 * std::max(1.0, std::abs(f));
        const bool float_ok = eb[i] == kBatchOk && std::abs(fb[i] - f) <= tol;
        float_strays += !float_ok;
        ASSERT_NEAR(g, fb[i], 1e-5 * std::max(1.0f, std::abs(fb[i]))) << what << " point " << i << "," << j << "," << k;
        if (float_ok) {
          ASSERT_NEAR(f, g, tol) << what << " point " << i << "," << j << "," << k;
          if (std::abs(f) > 1e-4 && (f > 0) != (g > 0)) ++mismatches;
        }
        if (r.attributes && f > 0 && g > 0) {
          for (int m = 0; m < tape->s_dim; ++m) {
            ASSERT_NEAR(sv[m], c.s[q * tape->s_dim + m], 1e-4 * std::max(1.0, std::abs(sv[m]))) << what;
          }
        }
      }
    }
  // Single precision strays from double at only a few points of any model here.
  EXPECT_LE(float_strays, long(c.f.size()) / 100) << what;
  EXPECT_EQ(mismatches, 0) << what;
  EXPECT_EQ(errors, st.errors) << what;
  EXPECT_NEAR(inside, st.inside, inside / 10000 + 2) << what;  // float vs double at |F| ~ 0
  EXPECT_EQ(c.blocks, st.culled + st.leaves) << what;
  EXPECT_LE(st.leaves * kBoxLeaf * kBoxLeaf * kBoxLeaf, 8L * r.nx * r.ny * r.nz) << what;
  if (errors) {
    EXPECT_FALSE(c.result.first_error.empty()) << what;
  }
}

std::shared_ptr<const Tape> tape_of(const std::string& text) {
  Compiled c = compile_text(text);
  EXPECT_TRUE(c.tape) << c.messages;
  return c.tape;
}

}  // namespace

TEST(BoxSampler, SphereMatchesBruteForce) {
  auto tape = tape_of("my_model(x[3], a[1]) { my_model = 1 - x[1]^2 - x[2]^2 - x[3]^2; }");
  ASSERT_TRUE(tape);
  BoxRequest r = BoxRequest::cube(-1.2, 1.2, 64);
  r.threads = 2;
  check_box(tape, r, "sphere");
  Collected c = collect(tape, r);
  EXPECT_GT(c.result.stats.culled, 0);
  EXPECT_GT(c.result.stats.inside, 0);
  // A grid whose sides are not multiples of a leaf, off-centre, one thread.
  BoxRequest odd;
  odd.nx = 37, odd.ny = 20, odd.nz = 9;
  odd.x0 = -1.3, odd.y0 = -0.7, odd.z0 = -0.2;
  odd.h = 0.07;
  odd.threads = 1;
  check_box(tape, odd, "sphere odd grid");
}

TEST(BoxSampler, CsgMatchesBruteForce) {
  auto tape = tape_of(
      "my_model(x[3], a[1]) { sp = 1 - x[1]^2 - x[2]^2 - x[3]^2;"
      " b = (0.8 - x[1]) & (0.8 + x[1]) & (0.8 - x[2]) & (0.8 + x[2]) & (0.8 - x[3]) & (0.8 + x[3]);"
      " c = 0.16 - x[1]^2 - x[2]^2; my_model = (sp & b) \\ c | (0.04 - (x[1] - 1)^2 - x[2]^2 - x[3]^2); }");
  ASSERT_TRUE(tape);
  BoxRequest r = BoxRequest::cube(-1.25, 1.25, 72);
  r.threads = 2;
  check_box(tape, r, "csg");
}

TEST(BoxSampler, CorpusModelMatchesBruteForce) {
  std::string path = std::string(HFX_SHARED_DIR) + "/corpus/models/doc_sample_superell_torus_soft.hf";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  std::vector<Diagnostic> d;
  auto p = Program::parse_file(path, d);
  ASSERT_TRUE(p);
  CompileOptions o;
  if (p->objects()[p->default_object()].a_dim >= 1) o.a = {1};
  auto tape = compile(*p, p->default_object(), o, d);
  ASSERT_TRUE(tape);
  BoxRequest r = BoxRequest::cube(-11, 11, 64);
  r.threads = 2;
  check_box(tape, r, "superell_torus_soft");
}

TEST(BoxSampler, FourDimensionalModelAtFixedTime) {
  auto tape = tape_of("my_model(x[4], a[1]) { my_model = 1 - x[1]^2 - 2 * x[2]^2 - x[3]^2 - x[4] + x[1] * x[4]; }");
  ASSERT_TRUE(tape);
  BoxRequest r = BoxRequest::cube(-1.2, 1.2, 40);
  r.at = {0, 0, 0, 0.3};
  check_box(tape, r, "4-D t=0.3");
  // Axes mapped to other coordinates: i -> x[4], j -> x[1], k -> x[3], x[2] fixed.
  r.axis[0] = 3, r.axis[1] = 0, r.axis[2] = 2;
  r.at = {0, 0.25, 0, 0};
  check_box(tape, r, "4-D permuted axes");
}

TEST(BoxSampler, RuntimeErrorsFlaggedAtTheSamePoints) {
  // log fails for x[1] <= -0.33 (no grid point within 2e-3 of that plane).
  auto tape = tape_of("my_model(x[3], a[1]) { my_model = 0.8 - x[1]^2 - x[2]^2 - x[3]^2 + 0.01 * log(x[1] + 0.33); }");
  ASSERT_TRUE(tape);
  BoxRequest r = BoxRequest::cube(-1.2, 1.2, 48);
  r.threads = 2;
  check_box(tape, r, "log errors");
  BoxGrid g = sample_box_dense(tape, r);
  EXPECT_GT(g.stats.errors, 0);
  EXPECT_LT(g.stats.errors, long(g.f.size()));
  EXPECT_NE(g.first_error.find("logarithm"), std::string::npos) << g.first_error;
}

TEST(BoxSampler, AttributesMatchAtInsidePoints) {
  auto tape = tape_of(
      "my_model(x[3], a[1], s[2]) { f = 1 - x[1]^2 - x[2]^2 - x[3]^2; s[1] = x[1] + 2 * x[3]; s[2] = x[2] * x[2];"
      " my_model = f; }");
  ASSERT_TRUE(tape);
  BoxRequest r = BoxRequest::cube(-1.2, 1.2, 48);
  r.attributes = true;
  r.threads = 2;
  check_box(tape, r, "attributes");
  Collected c = collect(tape, r);
  for (uint8_t k : c.kind) ASSERT_NE(k, kFull);  // full blocks are evaluated for their s[]
}

TEST(BoxSampler, DenseMatchesBlocks) {
  auto tape = tape_of("my_model(x[3], a[1]) { my_model = 0.5 - x[1]^2 - x[2]^2 - x[3]^2 + 0.3 * sin(5 * x[1]); }");
  ASSERT_TRUE(tape);
  BoxRequest r = BoxRequest::cube(-1, 1, 50);
  Collected c = collect(tape, r);
  BoxGrid g = sample_box_dense(tape, r);
  ASSERT_EQ(g.f.size(), c.f.size());
  EXPECT_EQ(g.f, c.f);
  EXPECT_EQ(g.error, c.error);
  EXPECT_EQ(g.stats.inside, c.result.stats.inside);
  EXPECT_EQ(g.stats.leaves, c.result.stats.leaves);
}

// Narrow bands: with a margin, a culled block keeps F's sign `margin` points around it; with
// an apron, evaluated blocks carry F beyond their faces too (also outside the grid), equal
// to the unpruned batch there; the stats count each grid point once, as without them.
TEST(BoxSampler, MarginAndApronForNarrowBands) {
  auto tape = tape_of(
      "my_model(x[3], a[1]) { sp = 1 - x[1]^2 - x[2]^2 - x[3]^2;"
      " my_model = (sp & (0.7 - x[3])) | (0.04 - (x[1] - 1)^2 - x[2]^2 - x[3]^2) + 0.001 * log(x[2] + 0.91); }");
  ASSERT_TRUE(tape);
  BoxRequest plain = BoxRequest::cube(-1.25, 1.25, 61);
  plain.threads = 2;
  BoxRequest r = plain;
  r.margin = 3;
  r.apron = 1;
  BatchEvaluator<float> batch(tape);
  auto batch_at = [&](int i, int j, int k, float* f, int32_t* err) {
    float x[3] = {float(r.x0 + i * r.h), float(r.y0 + j * r.h), float(r.z0 + k * r.h)};
    const float* xs[3] = {&x[0], &x[1], &x[2]};
    batch.eval(1, xs, nullptr, f, nullptr, err);
  };
  std::mutex m;
  long apron_points = 0, margin_points = 0;
  BoxResult res = sample_box(tape, r, [&](const BoxBlock& b) {
    std::lock_guard<std::mutex> lock(m);
    const int lo[3] = {b.i0, b.j0, b.k0}, size[3] = {b.ni, b.nj, b.nk};
    if (b.kind != BoxBlockKind::Evaluated) {
      // One sign (and no error) on the block grown by the margin.
      for (int k = b.k0 - r.margin; k < b.k0 + b.nk + r.margin; ++k)
        for (int j = b.j0 - r.margin; j < b.j0 + b.nj + r.margin; ++j)
          for (int i = b.i0 - r.margin; i < b.i0 + b.ni + r.margin; ++i) {
            float f;
            int32_t err;
            batch_at(i, j, k, &f, &err);
            ASSERT_EQ(err, kBatchOk) << i << "," << j << "," << k;
            if (std::abs(f) > 1e-5) {  // float rounding aside
              ASSERT_EQ(f > 0, b.kind == BoxBlockKind::Full) << i << "," << j << "," << k << " F " << f;
            }
            ++margin_points;
          }
      return;
    }
    ASSERT_EQ(b.apron, 1);
    const int pi = b.ni + 2, pj = b.nj + 2;
    for (int c = -1; c <= b.nk; ++c)
      for (int bj = -1; bj <= b.nj; ++bj)
        for (int a = -1; a <= b.ni; ++a) {
          const size_t p = (size_t(c + 1) * pj + bj + 1) * pi + a + 1;
          float f;
          int32_t err;
          batch_at(lo[0] + a, lo[1] + bj, lo[2] + c, &f, &err);
          ASSERT_EQ(err != kBatchOk, b.error[p] != 0) << a << "," << bj << "," << c;
          if (err == kBatchOk) {
            ASSERT_NEAR(b.f[p], f, 1e-5 * std::max(1.0f, std::abs(f)));
          }
          const bool outside_block = a < 0 || bj < 0 || c < 0 || a >= size[0] || bj >= size[1] || c >= size[2];
          apron_points += outside_block;
        }
  });
  EXPECT_GT(apron_points, 0);
  EXPECT_GT(margin_points, 0);
  BoxResult base = sample_box(tape, plain, [](const BoxBlock&) {});
  EXPECT_EQ(res.stats.errors, base.stats.errors);
  EXPECT_NEAR(res.stats.inside, base.stats.inside, base.stats.inside / 10000 + 2);
  EXPECT_GE(res.stats.leaves, base.stats.leaves);  // culling is more cautious with a margin
  BoxRequest bad = r;
  bad.apron = 4;
  EXPECT_THROW(sample_box(tape, bad, [](const BoxBlock&) {}), std::invalid_argument);
}

// BoxRequest::band: a block is culled only where its interval proves |F| > band, so every
// point with |F| <= band is evaluated (POV-Ray's clamped isosurface function relies on it).
TEST(BoxSampler, BandCullsOnlyBeyondTheBand) {
  auto tape = tape_of("my_model(x[3], a[1]) { my_model = 1 - x[1]^2 - x[2]^2 - x[3]^2; }");
  ASSERT_TRUE(tape);
  for (double band : {0.0, 0.3, 1.5}) {
    BoxRequest r = BoxRequest::cube(-2, 2, 65);
    r.threads = 2;
    r.band = band;
    Collected c = collect(tape, r);
    long evaluated = 0;
    for (size_t q = 0; q < c.f.size(); ++q) {
      ASSERT_EQ(c.hits[q], 1);
      if (c.kind[q] == kEvaluated) {
        ++evaluated;
        continue;
      }
      ASSERT_GT(std::abs(c.f[q]), band) << "culled block value within the band " << band;
      const int i = int(q % r.nx), j = int(q / r.nx % r.ny), k = int(q / (size_t(r.nx) * r.ny));
      const double x = r.x0 + i * r.h, y = r.y0 + j * r.h, z = r.z0 + k * r.h;
      ASSERT_GT(std::abs(1 - x * x - y * y - z * z), band) << x << "," << y << "," << z;
    }
    EXPECT_GT(c.result.stats.culled, 0) << band;  // the corners lie beyond every band here
    if (band > 0) {
      EXPECT_GT(evaluated, 0);
    }
  }
  BoxRequest bad = BoxRequest::cube(-1, 1, 9);
  bad.band = -1;
  EXPECT_THROW(sample_box(tape, bad, [](const BoxBlock&) {}), std::invalid_argument);
}

// A set cancel flag stops the samplers and the bounds search with hfx::Cancelled, before
// they start and while they run (set from another thread by the first block's callback).
TEST(BoxSampler, CancelFlagThrowsCancelled) {
  auto tape = tape_of("my_model(x[3], a[1]) { my_model = 1 - x[1]^2 - x[2]^2 - x[3]^2; }");
  ASSERT_TRUE(tape);
  std::atomic<bool> stop{true};
  BoxRequest r = BoxRequest::cube(-1.2, 1.2, 129);
  r.cancel = &stop;
  EXPECT_THROW(sample_box(tape, r, [](const BoxBlock&) {}), Cancelled);
  stop = false;
  std::atomic<long> after{0};
  EXPECT_THROW(sample_box(tape, r,
                          [&](const BoxBlock&) {
                            if (stop.exchange(true)) after.fetch_add(1);
                          }),
               Cancelled);
  EXPECT_LT(after.load(), 64);  // the blocks already under way when the flag was set, no more
  stop = false;
  EXPECT_NO_THROW(sample_box(tape, r, [](const BoxBlock&) {}));

  SliceRequest sr;
  sr.width = sr.height = 64;
  sr.cancel = &stop;
  stop = true;
  EXPECT_THROW(sample_slice(tape, sr), Cancelled);
  BoundsRequest br;
  br.cancel = &stop;
  EXPECT_THROW(find_bounds(tape, br), Cancelled);
  stop = false;
  EXPECT_EQ(find_bounds(tape, br).status, Bounds::Found);
}

// A region of the grid gives exactly the whole grid's blocks that meet it (same culling,
// same values), and no other: the contract hfx vdb's tiles rest on.
TEST(BoxSampler, RegionGivesTheWholeGridsBlocks) {
  auto tape = tape_of(
      "my_model(x[3], a[1]) { sp = 1 - x[1]^2 - x[2]^2 - x[3]^2;"
      " my_model = (sp & (0.7 - x[3])) | (0.04 - (x[1] - 1)^2 - x[2]^2 - x[3]^2); }");
  ASSERT_TRUE(tape);
  BoxRequest whole = BoxRequest::cube(-1.25, 1.25, 75);
  whole.threads = 2;
  whole.margin = 3;
  whole.apron = 1;
  using Key = std::array<int, 7>;
  auto run = [&](const BoxRequest& r) {
    std::map<Key, std::vector<float>> blocks;
    std::mutex m;
    sample_box(tape, r, [&](const BoxBlock& b) {
      std::lock_guard<std::mutex> lock(m);
      std::vector<float> v;
      if (b.kind == BoxBlockKind::Evaluated) {
        const size_t n = size_t(b.ni + 2 * b.apron) * (b.nj + 2 * b.apron) * (b.nk + 2 * b.apron);
        v.assign(b.f, b.f + n);
      } else {
        v.push_back(b.value);
      }
      blocks[{b.i0, b.j0, b.k0, b.ni, b.nj, b.nk, int(b.kind)}] = v;
    });
    return blocks;
  };
  const auto all = run(whole);
  BoxRequest part = whole;
  const int lo[3] = {16, 8, 40}, hi[3] = {48, 75, 64};
  for (int a = 0; a < 3; ++a) part.region_lo[a] = lo[a], part.region_hi[a] = hi[a];
  const auto some = run(part);
  size_t meeting = 0;
  for (const auto& [key, values] : all) {
    bool meets = true;
    for (int a = 0; a < 3; ++a) meets = meets && key[a] < hi[a] && key[a] + key[3 + a] > lo[a];
    if (!meets) continue;
    ++meeting;
    auto it = some.find(key);
    ASSERT_NE(it, some.end()) << key[0] << "," << key[1] << "," << key[2];
    EXPECT_EQ(it->second, values);
  }
  EXPECT_EQ(some.size(), meeting);
  EXPECT_GT(meeting, 10u);
  EXPECT_LT(meeting, all.size());
}
