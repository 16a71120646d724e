#pragma once
// Vectorized inner loops of the minimal fits' refinements (circle of a cylinder, sphere): sums
// over points stored by coordinate (double). Plain loops without Eigen types, compiled for the
// baseline and for AVX2 (chosen at run time). Sums are accumulated in a fixed number of lanes:
// the result differs from a sequential sum only by rounding.

#include <cstddef>

namespace cairn::perception::detail {

/// Sums of the Kasa circle fit over the points (x, y) relative to (mx, my), d = p - m,
/// s = |d|²: out = {Σdx², Σdx dy, Σdx, Σdy², Σdy, n, Σdx s, Σdy s, Σs}.
void kasaSums(const double* x, const double* y, std::size_t n, double mx, double my, double out[9]);

/// One Gauss-Newton step's sums for a circle (centre (cx, cy), radius r) over the points whose
/// distance len from the centre is at least 1e-9 with |len - r| <= band. With
/// J = (-dx / len, -dy / len, -1) and e = len - r: out = {H00, H01, H02, H11, H12, H22, g0, g1,
/// g2} (H = Σ J Jᵀ, g = Σ J e); the number of such points is H22.
void circleStepSums(const double* x, const double* y, std::size_t n, double cx, double cy, double r,
                    double band, double out[9]);

/// The points with |len - r| <= band (len: distance from (cx, cy)): out = {Σ dx / len,
/// Σ dy / len, count} (points at the centre itself count, with a zero direction).
void nearCircleSums(const double* x, const double* y, std::size_t n, double cx, double cy, double r,
                    double band, double out[3]);

/// Lanes of the values: lo[j] = min and hi[j] = max of v[i] over i ≡ j (mod kMinMaxLanes), for
/// n >= kMinMaxLanes.
inline constexpr std::size_t kMinMaxLanes = 16;
void laneMinMax(const double* v, std::size_t n, double lo[kMinMaxLanes], double hi[kMinMaxLanes]);

/// The face of a box each point (projections p0, p1, p2 on the box axes) belongs to: k, the
/// first axis of the largest |p_k - mid[k]| - half[k], when front[k] (that axis has a face
/// towards the camera, at plane[k]) and |p_k - plane[k]| < tau; else 3. code[i] receives it.
void boxFaceCodes(const double* p0, const double* p1, const double* p2, std::size_t n,
                  const double mid[3], const double half[3], const double plane[3],
                  const bool front[3], double tau, long long* code);

/// The same faces as boxFaceCodes, as values: face[k] receives the p_k[i] of the points with code
/// k, in order of i (count[k] of them; face[k] has room for n + 4 values).
void boxFaceValues(const double* p0, const double* p1, const double* p2, std::size_t n,
                   const double mid[3], const double half[3], const double plane[3],
                   const bool front[3], double tau, double* const face[3], std::size_t count[3]);

/// Points (xyz: n consecutive x, y, z triples) on the faces of a box towards the camera: with
/// q = Rt (x - c) (Rt row-major, q_k = (Rt_k0 w0 + Rt_k1 w1) + Rt_k2 w2) and k the first axis of
/// the largest |q_k| - h[k], a point counts for axis k when front[k] and |q_k - plane[k]| < tau,
/// and not when it also lies within tau of another front face's plane (a point along the edge of
/// two faces is evidence of neither: the narrow sides of a thin strip of one seen face hold all
/// of its points within tau of their planes).
void boxFaceCounts(const double* xyz, std::size_t n, const double Rt[9], const double c[3],
                   const double h[3], const double plane[3], const bool front[3], double tau,
                   long long counts[3]);

/// The pairs (u[i], v[i]) with lo <= key[i] <= hi, in order of i, to ou[0, count) and
/// ov[0, count); returns count. ou and ov have room for n + 4 values (values past count are
/// scratch).
std::size_t compactPairs(const double* key, double lo, double hi, const double* u, const double* v,
                         std::size_t n, double* ou, double* ov);

/// The t[i] with |t[i] - plane| < tau and |t[i] - plane| < r - rho[i] (points on a cylinder's cap
/// at plane), in order of i, to out[0, count); returns count. out has room for n + 4 values.
std::size_t capValues(const double* t, const double* rho, std::size_t n, double plane, double tau,
                      double r, double* out);

/// Whether some v[i] < lo or v[i] > hi.
bool anyOutside(const double* v, std::size_t n, double lo, double hi);

/// out[i] = ax x[i] + ay y[i] + az z[i].
void projectPoints(const double* x, const double* y, const double* z, std::size_t n, double ax,
                   double ay, double az, double* out);

/// projectPoints along three directions (a[k] = (ax, ay, az) of out[k]), the points read once:
/// the same values as three calls.
void projectPoints3(const double* x, const double* y, const double* z, std::size_t n,
                    const double a[3][3], double* const out[3]);

/// Coordinates relative to the line through c along the unit axis a: t[i] = (p_i - c)·a and
/// rho[i] = sqrt(max(|p_i - c|² - t[i]², 0)).
void axialCoordinates(const double* x, const double* y, const double* z, std::size_t n,
                      const double a[3], const double c[3], double* t, double* rho);

/// One Gauss-Newton step's sums for a sphere (centre (cx, cy, cz), radius r) over the points at
/// least 1e-9 from the centre. With J = (-d / len, -1), e = len - r: out = {H00, H01, H02, H03,
/// H11, H12, H13, H22, H23, H33, g0, g1, g2, g3}.
void sphereStepSums(const double* x, const double* y, const double* z, std::size_t n, double cx,
                    double cy, double cz, double r, double out[14]);

}  // namespace cairn::perception::detail
