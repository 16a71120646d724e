#include "extent_completion.h"

#include "cpu_features.h"
#include "fit_kernels.h"

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <Eigen/Geometry>
#include <limits>

namespace cairn::perception::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;

// How deep (m) a slab's interior point may lie inside another object's observed volume before
// the slab counts as entering it. The volumes are fitted primitives, free of sensor noise: a
// millimetre keeps a face that reaches a surface from penetrating it (a lifted object must come
// free of the surface it rests on).
constexpr double kObstacleMargin = 0.001;

// A planar face of a box or a cap of a cylinder.
struct Face {
  Eigen::Vector3d n;       // unit outward normal
  Eigen::Vector3d center;  // centre of the face
  // Box: the face is center ± t1 e1 ± t2 e2. Cylinder cap: a disc of `radius`.
  Eigen::Vector3d t1 = Eigen::Vector3d::Zero(), t2 = Eigen::Vector3d::Zero();
  double e1 = 0.0, e2 = 0.0;
  bool disc = false;
  double radius = 0.0;
  int axis = 0;  // box: index of the box axis along n; cylinder: 0
};

// The faces of a primitive (at most six; no allocation: made for every hypothesis).
struct Faces {
  Face face[6];
  std::size_t count = 0;
  std::size_t size() const { return count; }
  bool empty() const { return count == 0; }
  const Face& operator[](std::size_t i) const { return face[i]; }
  void push_back(const Face& f) { face[count++] = f; }
};

Faces facesOf(const Primitive& p) {
  Faces faces;
  if (const Box* b = p.box()) {
    const Eigen::Matrix3d R = b->R_CB.toRotationMatrix();
    const Eigen::Vector3d h = 0.5 * b->size;
    for (int k = 0; k < 3; ++k)
      for (int s = -1; s <= 1; s += 2) {
        Face f;
        f.n = s * R.col(k);
        f.center = b->center + f.n * h[k];
        const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
        f.t1 = R.col(k1);
        f.e1 = h[k1];
        f.t2 = R.col(k2);
        f.e2 = h[k2];
        f.axis = k;
        faces.push_back(f);
      }
  } else if (const Cylinder* c = p.cylinder()) {
    const Eigen::Vector3d a = c->axis.normalized();
    const Eigen::Vector3d other =
        std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d b1 = a.cross(other).normalized();
    const Eigen::Vector3d b2 = a.cross(b1);
    for (int s = -1; s <= 1; s += 2) {
      Face f;
      f.n = s * a;
      f.center = c->center + f.n * (0.5 * c->height);
      f.t1 = b1;
      f.t2 = b2;
      f.disc = true;
      f.radius = c->radius;
      faces.push_back(f);
    }
  }
  return faces;
}

// cos / sin of 2 pi k / n, k in [0, n) (the same values as computing them in place).
template <int N>
struct UnitCircle {
  UnitCircle() {
    for (int k = 0; k < N; ++k) {
      const double phi = 2.0 * kPi * k / N;
      c[k] = std::cos(phi);
      s[k] = std::sin(phi);
    }
  }
  double c[N], s[N];
};
const UnitCircle<24>& circle24() {
  static const UnitCircle<24> t;
  return t;
}
const UnitCircle<12>& circle12() {
  static const UnitCircle<12> t;
  return t;
}

int gridCount(double length, double spacing, int lo, int hi) {
  return std::clamp(static_cast<int>(std::ceil(length / spacing)) + 1, lo, hi);
}

double gridValue(int i, int n, double half) {
  return n <= 1 ? 0.0 : -half + 2.0 * half * static_cast<double>(i) / (n - 1);
}

// A free-space test point. `continues_observed`: it lies on the continuation of a face (or the
// side of a cylinder) that has points on it; that face would have been measured there too, so
// missing data counts as seen-through.
struct TestPoint {
  Eigen::Vector3d x;
  bool continues_observed;
};

// Which faces of a primitive have points on them (indexed like facesOf; a cylinder's side at
// index 2).
using Observed = std::array<bool, 6>;

// DepthImage::project with the intrinsics at hand (inlined: it runs for every test point). The
// rounding is lround's (half away from zero) without the library call.
struct Projector {
  explicit Projector(const DepthImage& depth)
      : k(depth.intrinsics()), u_end(k.width - 0.5), v_end(k.height - 0.5) {}
  bool operator()(const Eigen::Vector3d& p_C, int* u, int* v) const {
    if (!(p_C.z() > 1e-6)) return false;
    const double fu = k.fx * p_C.x() / p_C.z() + k.cx;
    const double fv = k.fy * p_C.y() / p_C.z() + k.cy;
    if (!(fu > -0.5 && fv > -0.5 && fu < u_end && fv < v_end)) return false;
    *u = std::clamp(roundHalfAway(fu), 0, k.width - 1);
    *v = std::clamp(roundHalfAway(fv), 0, k.height - 1);
    return true;
  }
  // lround for |x| < 2^31: the fraction x - trunc(x) is exact.
  static int roundHalfAway(double x) {
    int r = static_cast<int>(x);
    const double f = x - r;
    if (f >= 0.5) ++r;
    if (f <= -0.5) --r;
    return r;
  }
  const PinholeIntrinsics& k;
  const double u_end, v_end;  // the image's far edges, k.width - 0.5 and k.height - 0.5
};

// What the row kernel needs of a FreeSpaceTest: the intrinsics, the image's far edges and last
// pixel, the pixels (null: no data anywhere) and the margin.
struct RowParams {
  double fx, fy, cx, cy, u_end, v_end, u_last, v_last, width, margin;
  const float* pixels;
};

// FreeSpaceTest::operator() for the points base + off[i] (off: 3 doubles per point), four at a
// time with AVX2: adds to *known and *free what the scalar test adds, point by point the same
// operations on the same values (division, truncation and the rounding's comparisons are exact;
// no fused multiply-add); returns the number of points handled (n rounded down to a multiple of
// 4; the caller tests the rest).
__attribute__((target("avx2"))) int freeSpaceRowAvx2(const double* base, const double* off, int n,
                                                      bool continues_observed, const RowParams& p,
                                                      int* known, int* free) {
  const __m256d bx = _mm256_set1_pd(base[0]), by = _mm256_set1_pd(base[1]),
                bz = _mm256_set1_pd(base[2]);
  const __m256d fx = _mm256_set1_pd(p.fx), fy = _mm256_set1_pd(p.fy), cx = _mm256_set1_pd(p.cx),
                cy = _mm256_set1_pd(p.cy);
  const __m256d u_end = _mm256_set1_pd(p.u_end), v_end = _mm256_set1_pd(p.v_end);
  const __m256d u_last = _mm256_set1_pd(p.u_last), v_last = _mm256_set1_pd(p.v_last);
  const __m256d width = _mm256_set1_pd(p.width), margin = _mm256_set1_pd(p.margin);
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  const __m256d half = _mm256_set1_pd(0.5), minus_half = _mm256_set1_pd(-0.5);
  const __m256d no_data = _mm256_set1_pd(std::numeric_limits<double>::quiet_NaN());
  int k = 0, f = 0, i = 0;
  for (; i + 4 <= n; i += 4) {
    const double* o = off + 3 * static_cast<std::size_t>(i);
    const __m256d x = _mm256_add_pd(bx, _mm256_setr_pd(o[0], o[3], o[6], o[9]));
    const __m256d y = _mm256_add_pd(by, _mm256_setr_pd(o[1], o[4], o[7], o[10]));
    const __m256d z = _mm256_add_pd(bz, _mm256_setr_pd(o[2], o[5], o[8], o[11]));
    // Projector: in front of the camera and inside the image.
    const __m256d fu = _mm256_add_pd(_mm256_div_pd(_mm256_mul_pd(fx, x), z), cx);
    const __m256d fv = _mm256_add_pd(_mm256_div_pd(_mm256_mul_pd(fy, y), z), cy);
    __m256d in = _mm256_cmp_pd(z, _mm256_set1_pd(1e-6), _CMP_GT_OQ);
    in = _mm256_and_pd(in, _mm256_cmp_pd(fu, minus_half, _CMP_GT_OQ));
    in = _mm256_and_pd(in, _mm256_cmp_pd(fv, minus_half, _CMP_GT_OQ));
    in = _mm256_and_pd(in, _mm256_cmp_pd(fu, u_end, _CMP_LT_OQ));
    in = _mm256_and_pd(in, _mm256_cmp_pd(fv, v_end, _CMP_LT_OQ));
    const int in_mask = _mm256_movemask_pd(in);
    if (in_mask == 0) continue;
    // roundHalfAway: truncation, then the fraction's comparisons; the clamp (a macro: a lambda
    // would not be compiled for AVX2).
#define CAIRN_ROUND_CLAMP(a, last, out)                                                    \
  __m256d out = _mm256_round_pd(a, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);               \
  {                                                                                        \
    const __m256d frac = _mm256_sub_pd(a, out);                                            \
    out = _mm256_add_pd(out, _mm256_and_pd(_mm256_cmp_pd(frac, half, _CMP_GE_OQ), one));  \
    out = _mm256_sub_pd(out,                                                               \
                        _mm256_and_pd(_mm256_cmp_pd(frac, minus_half, _CMP_LE_OQ), one));  \
    out = _mm256_max_pd(_mm256_min_pd(out, last), zero);                                   \
  }
    CAIRN_ROUND_CLAMP(fu, u_last, u)
    CAIRN_ROUND_CLAMP(fv, v_last, v)
#undef CAIRN_ROUND_CLAMP
    // The pixel index (an exact integer), 0 for the points outside.
    const __m256d index = _mm256_and_pd(_mm256_add_pd(_mm256_mul_pd(v, width), u), in);
    const __m256d d =
        p.pixels ? _mm256_cvtps_pd(_mm_i32gather_ps(p.pixels, _mm256_cvttpd_epi32(index), 4))
                 : no_data;
    const __m256d finite = _mm256_cmp_pd(_mm256_sub_pd(d, d), zero, _CMP_EQ_OQ);
    using N = KinectAxialNoise;
    const __m256d dz = _mm256_sub_pd(z, _mm256_set1_pd(N::kNearest));
    const __m256d noise = _mm256_mul_pd(
        _mm256_set1_pd(3.0),
        _mm256_add_pd(_mm256_set1_pd(N::kBase),
                      _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(N::kQuadratic), dz), dz)));
    const __m256d beyond = _mm256_add_pd(_mm256_add_pd(z, margin), noise);
    const int seen = in_mask & _mm256_movemask_pd(finite);
    k += __builtin_popcount(static_cast<unsigned>(seen));
    f += __builtin_popcount(
        static_cast<unsigned>(seen & _mm256_movemask_pd(_mm256_cmp_pd(d, beyond, _CMP_GT_OQ))));
    if (continues_observed) {
      const int missing = __builtin_popcount(static_cast<unsigned>(in_mask & ~seen));
      k += missing;
      f += missing;
    }
  }
  *known += k;
  *free += f;
  return i;
}

// The free-space test of a slab, one test point at a time (the counts do not depend on the
// points' order): violated when at least two of the test points with a known outcome, and at
// least a quarter of them, are seen through.
struct FreeSpaceTest {
  FreeSpaceTest(const DepthImage& image, double free_margin)
      : depth(image), pixels(image.data()), width(image.intrinsics().width), project(image),
        margin(free_margin) {}
  // The points base + offsets[i], i in [0, n) (the AVX2 kernel when the CPU has it).
  void row(const Eigen::Vector3d& base, const Eigen::Vector3d* offsets, int n,
           bool continues_observed) {
    static const bool avx2 = cpuHasAvx2();
    int i = 0;
    if (avx2 && n >= 4) {
      const PinholeIntrinsics& k = project.k;
      const RowParams p{k.fx,        k.fy,           k.cx, k.cy,   project.u_end,
                        project.v_end, k.width - 1.0, k.height - 1.0,
                        static_cast<double>(width), margin, pixels};
      i = freeSpaceRowAvx2(base.data(), offsets[0].data(), n, continues_observed, p, &known,
                           &free);
    }
    for (; i < n; ++i) (*this)(TestPoint{base + offsets[i], continues_observed});
  }
  void operator()(const TestPoint& t) {
    int u, v;
    if (!project(t.x, &u, &v)) return;
    // depth.depth(u, v) inlined (u, v are inside the image).
    const double d = pixels ? static_cast<double>(pixels[static_cast<std::size_t>(v) * width + u])
                            : std::numeric_limits<double>::quiet_NaN();
    if (!std::isfinite(d)) {
      if (t.continues_observed) ++known, ++free;
      return;
    }
    ++known;
    const double z = t.x.z();
    // kinectAxialNoise(z), inlined.
    using N = KinectAxialNoise;
    if (d > z + margin + 3.0 * (N::kBase + N::kQuadratic * (z - N::kNearest) * (z - N::kNearest)))
      ++free;
  }
  // With `remaining` points still untested (each can add at most 1 to known and to free): 1
  // violated whatever they give, 0 not violated whatever they give, -1 open.
  int outcome(int remaining) const {
    if (free >= 2 && 4 * free >= known + remaining) return 1;
    if (free + remaining < 2 || 4 * free + 3 * remaining < known) return 0;
    return -1;
  }
  bool violated() const { return outcome(0) == 1; }

  const DepthImage& depth;
  const float* const pixels;  // depth.data()
  const std::size_t width;    // image columns
  const Projector project;
  const double margin;
  int known = 0, free = 0;
};

// The free-space test points of the slabs beyond face f: the camera-facing surfaces of the slab
// between offsets d0 < d1. Box face: the strips continuing the four adjacent faces (those facing
// the camera; two rows, at the slab's mid-plane and outer plane, of points along each) and a grid
// over the outer face when it faces the camera; cylinder cap: the side (24 directions, two rows)
// and the centre and two rings of the outer disc. What does not depend on the slab's offsets
// (which strips face the camera, the grid offsets) is computed once per face; each test point is
// the same sum of the same terms as computed in place. The test stops as soon as its outcome is
// decided (the counts do not depend on the points' order, and the points not yet tested can add
// at most their number to the known and free counts).
class SlabTester {
 public:
  // `inset`: the strips continuing the adjacent faces are tested that far inside them (at most
  // half the box's half-size), so that a face fitted within `inset` of the true one does not see
  // past the object: a side seen at a grazing angle (a box below a camera looking nearly
  // straight down) would otherwise see the surface far below it through a test point a
  // millimetre outside it, and keep the hidden bottom from reaching down.
  SlabTester(const Face& f, const Observed& observed, double inset) : f_(f) {
    if (!f.disc) {
      struct Strip {
        Eigen::Vector3d m;  // outward normal of the strip
        double hm;          // offset of the strip from the face centre along m
        Eigen::Vector3d e;  // direction along the strip
        double he;
        int face;  // index of the face the strip continues
      };
      const int k1 = (f.axis + 1) % 3, k2 = (f.axis + 2) % 3;
      const Strip strips[4] = {{f.t1, f.e1, f.t2, f.e2, 2 * k1 + 1},
                               {-f.t1, f.e1, f.t2, f.e2, 2 * k1},
                               {f.t2, f.e2, f.t1, f.e1, 2 * k2 + 1},
                               {-f.t2, f.e2, f.t1, f.e1, 2 * k2}};
      // The offsets along a strip: the two strips along t2 share theirs, as do those along t1.
      int filled[4] = {-1, -1, -1, -1};  // strip whose offsets strip s shares
      for (int k = 0; k < 4; ++k) {
        const Strip& s = strips[k];
        if (s.m.dot(-(f.center + s.m * s.hm)) <= 0.0) continue;  // faces away from the camera
        // The strip lies `inset` inside the face it continues (see the constructor's comment).
        const Eigen::Vector3d base = f.center + s.m * (s.hm - std::min(inset, 0.5 * s.hm));
        Row& r = strips_[n_strips_++];
        r.base = base;
        r.continues_observed = observed[static_cast<std::size_t>(s.face)];
        r.n = gridCount(2 * s.he, 0.006, 3, 24);
        const int twin = k ^ 1;  // the strip on the other side, along the same direction
        if (filled[twin] >= 0) {
          r.offset = strips_[filled[twin]].offset;
        } else {
          r.offset = offsets_[k / 2];
          for (int i = 0; i < r.n; ++i) r.offset[i] = s.e * gridValue(i, r.n, s.he);
        }
        filled[k] = n_strips_ - 1;
        side_points_ += 2 * r.n;
      }
      n1_ = gridCount(2 * f.e1, 0.008, 2, 16);
      n2_ = gridCount(2 * f.e2, 0.008, 2, 16);
    } else {
      // The side's test points lie `inset` inside it, as the strips of a box face do: a cap
      // seen in part (beside an occluder) gives a centre and radius within millimetres, and a
      // side a millimetre outside the true one would see past the object.
      const UnitCircle<24>& c24 = circle24();
      const double rho = f.radius - std::min(inset, 0.5 * f.radius);
      for (int k = 0; k < 24; ++k) {
        side_dir_[k] = c24.c[k] * f.t1 + c24.s[k] * f.t2;
        side_offset_[k] = side_dir_[k] * rho;
      }
      side_points_ = 48;
      side_observed_ = observed[2];
      const UnitCircle<12>& c12 = circle12();
      const double rhos[2] = {0.5 * f.radius, 0.95 * f.radius};
      for (int r = 0; r < 2; ++r)
        for (int k = 0; k < 12; ++k) ring_[r][k] = rhos[r] * (c12.c[k] * f.t1 + c12.s[k] * f.t2);
    }
  }

  // Whether the slab between offsets d0 < d1 violates free space (see FreeSpaceTest).
  bool violated(double d0, double d1, const DepthImage& depth, double margin) const {
    FreeSpaceTest test(depth, margin);
    const double rows[2] = {0.5 * (d0 + d1), d1};
    const Eigen::Vector3d outer = f_.center + f_.n * d1;
    const bool outer_visible = f_.n.dot(-outer) > 0.0;
    int remaining = side_points_ + (outer_visible ? (f_.disc ? 25 : n1_ * n2_) : 0);
    auto decided = [&]() { return test.outcome(remaining); };
    if (!f_.disc) {
      for (int s = 0; s < n_strips_; ++s) {
        const Row& r = strips_[s];
        for (double t : rows) {
          const Eigen::Vector3d row = r.base + f_.n * t;
          test.row(row, r.offset, r.n, r.continues_observed);
          remaining -= r.n;
          if (const int d = decided(); d >= 0) return d == 1;
        }
      }
      if (outer_visible) {
        if (!grid_ready_) {
          for (int i = 0; i < n1_; ++i) grid1_[i] = f_.t1 * gridValue(i, n1_, f_.e1);
          for (int j = 0; j < n2_; ++j) grid2_[j] = f_.t2 * gridValue(j, n2_, f_.e2);
          grid_ready_ = true;
        }
        for (int i = 0; i < n1_; ++i) {
          test.row(outer + grid1_[i], grid2_, n2_, false);
          remaining -= n2_;
          if (const int d = decided(); d >= 0) return d == 1;
        }
      }
    } else {
      for (double t : rows) {
        const Eigen::Vector3d row = f_.center + f_.n * t;
        for (int k = 0; k < 24; ++k) {
          const Eigen::Vector3d x = row + side_offset_[k];
          if (side_dir_[k].dot(-x) > 0.0) test(TestPoint{x, side_observed_});
        }
        remaining -= 24;
        if (const int d = decided(); d >= 0) return d == 1;
      }
      if (outer_visible) {
        test(TestPoint{outer, false});
        remaining -= 1;
        for (int r = 0; r < 2; ++r) {
          test.row(outer, ring_[r], 12, false);
          remaining -= 12;
          if (const int d = decided(); d >= 0) return d == 1;
        }
      }
    }
    return test.violated();
  }

 private:
  struct Row {
    Eigen::Vector3d base;
    bool continues_observed = false;
    int n = 0;
    Eigen::Vector3d* offset = nullptr;  // n offsets along the strip (in offsets_)
  };
  const Face& f_;
  int side_points_ = 0;  // test points of the strips / the side per slab (at most)
  // Box face.
  Row strips_[4];
  int n_strips_ = 0;
  Eigen::Vector3d offsets_[2][24];  // along t2 (strips 0, 1) and t1 (strips 2, 3)
  int n1_ = 0, n2_ = 0;
  // The outer face's grid offsets, made when the outer face is first seen facing the camera.
  mutable bool grid_ready_ = false;
  mutable Eigen::Vector3d grid1_[16], grid2_[16];
  // Cylinder cap.
  Eigen::Vector3d side_dir_[24], side_offset_[24], ring_[2][12];
  bool side_observed_ = false;  // the side has points (Observed's index 2)
};

// Interior test points of the slab between offsets d0 < d1 beyond face f: a grid over the face
// (box) or the centre and two rings (cylinder cap) at the slab's mid-plane and outer plane.
void slabInteriorPoints(const Face& f, double d0, double d1, std::vector<Eigen::Vector3d>* out) {
  out->clear();
  for (double t : {0.5 * (d0 + d1), d1}) {
    const Eigen::Vector3d c = f.center + f.n * t;
    if (!f.disc) {
      const int n1 = gridCount(2 * f.e1, 0.01, 3, 12), n2 = gridCount(2 * f.e2, 0.01, 3, 12);
      // c + t1 g_i + t2 g_j, summed in that order (the row's first sum made once).
      Eigen::Vector3d along2[12];
      for (int j = 0; j < n2; ++j) along2[j] = f.t2 * gridValue(j, n2, 0.95 * f.e2);
      for (int i = 0; i < n1; ++i) {
        const Eigen::Vector3d row = c + f.t1 * gridValue(i, n1, 0.95 * f.e1);
        for (int j = 0; j < n2; ++j) out->push_back(row + along2[j]);
      }
    } else {
      out->push_back(c);
      const UnitCircle<12>& c12 = circle12();
      for (double rho : {0.5 * f.radius, 0.95 * f.radius})
        for (int k = 0; k < 12; ++k)
          out->push_back(c + rho * (c12.c[k] * f.t1 + c12.s[k] * f.t2));
    }
  }
}

// A box holding every interior test point of the slab between offsets d0 < d1 beyond face f (the
// grid's or rings' reach along each axis, plus a micrometre for rounding): when it meets none of
// the obstacles' bounds, no test point can lie inside an obstacle.
Eigen::AlignedBox3d slabInteriorBounds(const Face& f, double d0, double d1) {
  Eigen::Vector3d half;
  for (int a = 0; a < 3; ++a)
    half[a] = (f.disc ? f.radius * (std::abs(f.t1[a]) + std::abs(f.t2[a]))
                      : std::abs(f.t1[a]) * f.e1 + std::abs(f.t2[a]) * f.e2) +
              1e-6;
  Eigen::AlignedBox3d box;  // empty
  for (double t : {0.5 * (d0 + d1), d1}) {
    const Eigen::Vector3d c = f.center + f.n * t;
    box.extend(c - half);
    box.extend(c + half);
  }
  return box;
}

// Whether at least two of the points lie deeper than `margin` inside one of the obstacles
// `candidates` (indices into obstacles and bounds).
bool entersObstacle(const std::vector<Eigen::Vector3d>& points,
                    const std::vector<Primitive>& obstacles,
                    const std::vector<Eigen::AlignedBox3d>& bounds,
                    const std::vector<std::size_t>& candidates, double margin) {
  for (std::size_t k : candidates) {
    int inside = 0;
    for (const Eigen::Vector3d& x : points) {
      if (!bounds[k].contains(x)) continue;
      if (obstacles[k].signedDistance(x) < -margin && ++inside >= 2) return true;
    }
  }
  return false;
}

// Buffers reused by a thread's calls (no allocation per hypothesis or extension step).
struct Scratch {
  std::vector<Eigen::Vector3d> interior;  // freeExtension's slab interior points
  std::vector<Primitive> near;            // hiddenExtents' obstacles within reach
  std::vector<Eigen::AlignedBox3d> bounds;  // and their bounds
  std::vector<std::size_t> meets;           // freeExtension's obstacles near a slab
};

// Not inlined: a thread_local with a constructor costs a call each time its address is taken,
// so each function takes the reference once.
__attribute__((noinline)) Scratch& scratch() {
  thread_local Scratch buffers;
  return buffers;
}

// What ended an extension search.
enum class Stop { kLimit, kFreeSpace, kObstacle };

// Largest δ in [0, limit] (in steps) such that the slab [0, δ] beyond f neither violates free
// space nor enters an obstacle; `stop` (if not null) receives what ended the search.
double freeExtension(const Face& f, const Observed& observed, double limit, const DepthImage& depth,
                     const ExtentOptions& o, const std::vector<Primitive>& obstacles = {},
                     const std::vector<Eigen::AlignedBox3d>& bounds = {}, Stop* stop = nullptr) {
  Scratch& buffers = scratch();
  std::vector<Eigen::Vector3d>& interior = buffers.interior;
  std::vector<std::size_t>& meets = buffers.meets;
  const SlabTester tester(f, observed, o.margin);
  double d = 0.0;
  Stop why = Stop::kLimit;
  while (d < limit - 1e-9) {
    const double d1 = std::min(d + o.step, limit);
    if (tester.violated(d, d1, depth, o.margin)) {
      why = Stop::kFreeSpace;
      break;
    }
    // Only the obstacles whose bounds meet the box around the slab's interior points can hold
    // any of them.
    meets.clear();
    if (!obstacles.empty()) {
      const Eigen::AlignedBox3d reach = slabInteriorBounds(f, d, d1);
      for (std::size_t k = 0; k < bounds.size(); ++k)
        if (reach.intersects(bounds[k])) meets.push_back(k);
    }
    if (!meets.empty()) {
      slabInteriorPoints(f, d, d1, &interior);
      if (entersObstacle(interior, obstacles, bounds, meets, kObstacleMargin)) {
        why = Stop::kObstacle;
        break;
      }
    }
    d = d1;
  }
  if (stop) *stop = why;
  return d;
}

// How far face f can move outwards before a part of it goes below the table (infinite when it
// does not move downwards). A face that points down (descending at least cos 60° per unit, like
// touchTable's bottom face) stops exactly at the table, where it touches it. A face that moves
// nearly parallel to the table may take the primitive up to `tolerance` below it: a hypothesis
// resting on the table leans by a fraction of a degree within the noise, and without the
// tolerance its side faces could not move at all, since their bottom edge lies on the table.
double tableLimit(const Face& f, const Table& table, double tolerance) {
  const double down = -f.n.dot(table.normal);  // descent per unit of extension
  if (down <= 1e-6) return std::numeric_limits<double>::infinity();
  double lowest;
  if (!f.disc) {
    lowest = std::numeric_limits<double>::infinity();
    for (int s1 = -1; s1 <= 1; s1 += 2)
      for (int s2 = -1; s2 <= 1; s2 += 2)
        lowest = std::min(lowest, table.height(f.center + s1 * f.e1 * f.t1 + s2 * f.e2 * f.t2));
  } else {
    lowest = table.height(f.center) - f.radius * std::sqrt(std::max(0.0, 1.0 - down * down));
  }
  if (down < 0.5) lowest += tolerance;
  return std::max(0.0, lowest / down);
}

// Whether a face faces the camera (at the origin).
bool frontFacing(const Face& f) { return f.n.dot(-f.center) > 0.0; }

// Which faces have points on them: a point belongs to the face nearest to it (box: the axis
// along which it lies farthest out; cylinder: a cap when nearer to it than to the side), only
// camera-facing faces can hold points, and a face is observed with at least max(4, 1.5 %) of
// the points within the inlier threshold (box: and not within it of another camera-facing face's
// plane as well, see boxFaceCounts).
Observed observedFaces(const Primitive& p, const Faces& faces,
                       const std::vector<Eigen::Vector3d>& points, double tau) {
  int counts[6] = {0, 0, 0, 0, 0, 0};
  if (const Box* b = p.box()) {
    const Eigen::Matrix3d Rt = b->R_CB.toRotationMatrix().transpose();
    const Eigen::Vector3d h = 0.5 * b->size;
    int front[3];  // index of the camera-facing face of each axis, or -1
    for (int k = 0; k < 3; ++k) {
      front[k] = -1;
      for (int s = 0; s < 2; ++s)
        if (frontFacing(faces[static_cast<std::size_t>(2 * k + s)])) front[k] = 2 * k + s;
    }
    // Per point (a vectorized kernel): q = Rt (x - centre), k the first axis of the largest
    // |q_k| - h_k, counted on front[k] when |q_k - plane_k| < tau.
    double rt[9], plane[3];
    bool has_front[3];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) rt[3 * r + k] = Rt(r, k);
    for (int k = 0; k < 3; ++k) {
      has_front[k] = front[k] >= 0;
      plane[k] = (front[k] % 2 ? 1.0 : -1.0) * h[k];
    }
    const double c3[3] = {b->center.x(), b->center.y(), b->center.z()};
    const double h3[3] = {h.x(), h.y(), h.z()};
    long long axis_counts[3];
    boxFaceCounts(points.empty() ? nullptr : points.front().data(), points.size(), rt, c3, h3,
                  plane, has_front, tau, axis_counts);
    for (int k = 0; k < 3; ++k)
      if (front[k] >= 0) counts[static_cast<std::size_t>(front[k])] += static_cast<int>(axis_counts[k]);
  } else if (const Cylinder* c = p.cylinder()) {
    const double h = 0.5 * c->height;
    const bool front_cap[2] = {frontFacing(faces[0]), frontFacing(faces[1])};
    for (const Eigen::Vector3d& x : points) {
      const Eigen::Vector3d w = x - c->center;
      const double t = w.dot(c->axis);
      const double rho = std::sqrt(std::max(w.squaredNorm() - t * t, 0.0));
      const double to_cap = std::abs(std::abs(t) - h);
      const double to_side = std::abs(rho - c->radius);
      if (to_cap < tau && rho < c->radius + tau && to_cap < to_side) ++counts[t > 0 ? 1 : 0];
      // The side (index 2): a point on it, not within the band of a camera-facing cap's plane
      // (the rim of a cap seen alone is evidence of the cap only).
      const bool near_front_cap = (front_cap[1] && std::abs(t - h) < tau) ||
                                  (front_cap[0] && std::abs(t + h) < tau);
      if (to_side < tau && std::abs(t) < h + tau && !near_front_cap) ++counts[2];
    }
    for (std::size_t i = 0; i < faces.size(); ++i)
      if (!frontFacing(faces[i])) counts[i] = 0;
  }
  const int need = std::max(4, static_cast<int>(std::ceil(0.015 * points.size())));
  Observed observed{};
  for (std::size_t i = 0; i < faces.size(); ++i) observed[i] = counts[i] >= need;
  if (p.cylinder()) observed[2] = counts[2] >= need;
  return observed;
}

}  // namespace

Primitive extendFace(const Primitive& p, const Eigen::Vector3d& direction_C, double amount) {
  if (const Box* b = p.box()) {
    const Eigen::Matrix3d R = b->R_CB.toRotationMatrix();
    int k;
    const double c = (R.transpose() * direction_C).cwiseAbs().maxCoeff(&k);
    if (c < 0.5) return p;
    const double s = R.col(k).dot(direction_C) > 0 ? 1.0 : -1.0;
    Box out = *b;
    out.size[k] += amount;
    out.center += s * R.col(k) * (0.5 * amount);
    return out;
  }
  if (const Cylinder* cyl = p.cylinder()) {
    const double c = cyl->axis.dot(direction_C);
    if (std::abs(c) < 0.5) return p;
    Cylinder out = *cyl;
    out.height += amount;
    out.center += (c > 0 ? 1.0 : -1.0) * cyl->axis * (0.5 * amount);
    return out;
  }
  return p;
}

Primitive touchTable(const Primitive& p, const Table& table, const DepthImage& depth,
                     const ExtentOptions& o) {
  if (p.sphere()) return p;
  const Faces faces = facesOf(p);
  int bottom = -1;
  double best = 0.5;  // cos 60 degrees
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const double down = -faces[i].n.dot(table.normal);
    if (down > best) best = down, bottom = static_cast<int>(i);
  }
  if (bottom < 0) return p;
  const Face& f = faces[bottom];
  // Height of the lowest point of the bottom face.
  double lowest;
  if (!f.disc) {
    lowest = std::numeric_limits<double>::infinity();
    for (int s1 = -1; s1 <= 1; s1 += 2)
      for (int s2 = -1; s2 <= 1; s2 += 2)
        lowest = std::min(lowest, table.height(f.center + s1 * f.e1 * f.t1 + s2 * f.e2 * f.t2));
  } else {
    lowest = table.height(f.center) - f.radius * std::sqrt(std::max(0.0, 1.0 - best * best));
  }
  if (!std::isfinite(lowest) || lowest > o.snap_distance) return p;
  const double amount = lowest / best;  // > 0 extends downwards, < 0 shrinks
  if (amount < 0.0) {
    const double size = p.box() ? p.box()->size[f.axis] : p.cylinder()->height;
    if (size + amount < o.min_size) return p;
    return extendFace(p, f.n, amount);
  }
  if (amount < 1e-6) return p;
  // Missing data under the object counts as unknown here (no observed faces): only a gap seen
  // through to a farther surface keeps the object off the table.
  const Observed none{};
  if (freeExtension(f, none, amount, depth, o) < amount - 1e-9) return p;  // seen empty
  return extendFace(p, f.n, amount);
}

std::vector<HiddenExtent> hiddenExtents(const Primitive& p,
                                        const std::vector<Eigen::Vector3d>& points,
                                        const Table& table, const DepthImage& depth,
                                        const ExtentOptions& o,
                                        const std::vector<Primitive>& obstacles) {
  std::vector<HiddenExtent> hidden;
  const Faces faces = facesOf(p);
  if (faces.empty()) return hidden;
  // A face pointing down is bounded by the table below it, not by the cap: the hidden bottom of
  // a box taller than the cap, seen from above, must be able to reach the table it stands on
  // (the cap bounds the extents that nothing else bounds).
  const auto limitOf = [&](const Face& f, double to_table) {
    const bool down = -f.n.dot(table.normal) >= 0.5;
    return down && std::isfinite(to_table) ? to_table : std::min(o.max_extension, to_table);
  };
  double longest = o.max_extension;
  for (std::size_t i = 0; i < faces.size(); ++i)
    longest = std::max(longest, limitOf(faces[i], tableLimit(faces[i], table, o.margin)));
  // Only obstacles within reach of an extension matter.
  Eigen::AlignedBox3d reach = p.bounds();
  reach.min().array() -= longest;
  reach.max().array() += longest;
  Scratch& buffers = scratch();
  std::vector<Primitive>& near = buffers.near;
  std::vector<Eigen::AlignedBox3d>& bounds = buffers.bounds;
  near.clear();
  bounds.clear();
  for (const Primitive& q : obstacles) {
    Eigen::AlignedBox3d b = q.bounds();
    if (!b.intersects(reach)) continue;
    b.min().array() += kObstacleMargin;  // points inside deeper than the margin only
    b.max().array() -= kObstacleMargin;
    near.push_back(q);
    bounds.push_back(b);
  }
  const Observed observed = observedFaces(p, faces, points, o.inlier_threshold);
  for (std::size_t i = 0; i < faces.size(); ++i) {
    if (observed[i]) continue;
    const double to_table = tableLimit(faces[i], table, o.margin);
    const double limit = limitOf(faces[i], to_table);
    if (limit <= 1e-4) continue;
    Stop stop = Stop::kLimit;
    const double d = freeExtension(faces[i], observed, limit, depth, o, near, bounds, &stop);
    if (d <= 1e-4) continue;
    // Contact: a face pointing up or down whose range ends at the table or at another object's
    // volume within the snap distance; surface: the same beyond it (see HiddenExtent).
    const bool vertical = std::abs(faces[i].n.dot(table.normal)) >= 0.5;
    const bool at_surface =
        stop == Stop::kObstacle || (stop == Stop::kLimit && limit >= to_table);
    const bool ends_at_surface = vertical && at_surface;
    hidden.push_back(HiddenExtent{faces[i].n, d, ends_at_surface && d <= o.snap_distance,
                                  ends_at_surface && d > o.snap_distance});
  }
  return hidden;
}

}  // namespace cairn::perception::detail
