// The attainable set of a flat table (roll, pitch, yaw, thrust) as slabs, for the
// prioritized allocator's closed form (prioritized_facets.hpp, docs/prioritized.md
// section 3). Z = {E u : lo <= u <= hi} is a zonotope with generators E_i; with the yaw or
// thrust axis left free over a segment (what a level has not fixed yet) it stays one, with
// e_yaw or e_thrust as an extra generator. A zonotope in R^4 is the intersection of the
// slabs lower <= n.x <= upper over the normals n orthogonal to three of its generators, so
// the normals depend on E alone (found once per table) and the limits only move the bounds
// (the support function, once per set of limits). A failed rotor (lo = hi = 0) leaves the
// normals valid (the slabs of its subsets become redundant, none is missing).
#pragma once

#include <cstdint>

#include "mixer/fp_strict.hpp"
#include "mixer/tables.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// Above this the normals' count (~N^3 / 6) outweighs the simplex: no closed form.
inline constexpr int kMaxFacetRotors = 8;
inline constexpr float kDependentNormal = 1e-5f;  // |n| of unit generators below: dependent
inline constexpr float kSameNormal = 1e-6f;       // a normal already held (per component)
// |n.E_i| below: motor i lies in the slab's face, its term exactly 0 (not a rounding residue
// that would give a face of zero width a width, and a ray along it a step)
inline constexpr float kInSlabFace = 1e-6f;
inline constexpr float kInFace = 1e-4f;   // |n.E_i| below: motor i lies in the face, free
inline constexpr float kOffFace = 1e-2f;  // |n.E_i| above: held at a limit (between: unclear)
inline constexpr float kParallelRay = 1e-6f;  // |n.v| / |v| below: the slab does not bound

// Normals: three motors, two motors and e_yaw, two and e_thrust, one and both; each class
// padded with zero normals (they bound nothing) to a multiple of 4, for 4-wide loops.
template <int N>
constexpr int facet_capacity() {
  return N >= 3 && N <= kMaxFacetRotors ? N * (N - 1) * (N - 2) / 6 + N * (N - 1) + N + 12 : 4;
}

// Normal classes by the free segments they come with: normals [begin[c], begin[c + 1])
// for c = 0 (with e_yaw), 1 (E alone), 2 (with e_thrust), 3 (with both). So a level with
// yaw free reads [begin[0], begin[2]), one with thrust free [begin[1], begin[3]), with
// both [begin[0], begin[4]) and with neither [begin[1], begin[2]).
template <int N>
struct ZonotopeFacets {
  static constexpr int K = facet_capacity<N>();
  alignas(16) float n[4][K] = {};   // unit normals by axis: roll, pitch, yaw, thrust
  alignas(16) float lower[K] = {}, upper[K] = {};  // min, max of n.x over Z, for lo, hi below
  alignas(16) float yaw_pos[K] = {};     // max(n_yaw, 0), min(n_yaw, 0), the same of n_t:
  alignas(16) float yaw_neg[K] = {};     // a segment's widening without a min or max per
  alignas(16) float thrust_pos[K] = {};  // slab (facet_ray.hpp)
  alignas(16) float thrust_neg[K] = {};
  alignas(16) float thrust_inv[K] = {};  // 1 / n_t (0: |n_t| <= kParallelRay): e_thrust's rays
  // n_k . E_i (0 below kInSlabFace), by motor: the support function's terms, so a failed
  // rotor's bounds and the tie-break's held motors need no dot product per cycle
  alignas(16) float term[N][K] = {};
  // per slab, bit i: n.E_i >= kOffFace (pos), <= -kOffFace (neg), |n.E_i| within (kInFace,
  // kOffFace) (unclear): what a touched face holds at hi, at lo (or the reverse), or cannot
  std::uint16_t pos[K] = {}, neg[K] = {}, unclear[K] = {};  // place (facet_fiber.hpp)
  float lo[N] = {}, hi[N] = {};  // the limits the bounds are for
  unsigned stopped = 0u;          // bit i: lo_i = hi_i for those (facet_fiber.hpp)
  float t0_lo = 0.0f, t0_hi = 0.0f;  // the thrusts with roll = pitch = yaw = 0: [t0_lo, t0_hi]
  // the bounds and T_0's interval with motor i stopped (lo = hi = 0) and the others at lo,
  // hi: a failed rotor's cycle reads them as they are (2 N K floats: 8 KB for 8 rotors)
  alignas(16) float stopped_lower[N][K] = {}, stopped_upper[N][K] = {};
  float t0_stopped[N][2] = {}, g[N][4] = {};  // g: the generators E_i, by the axes above
  alignas(16) float mix[4][N] = {};  // P's columns of those axes (P a for a by these axes)
  int begin[5] = {}, e_end = 0;  // multiples of 4; the end of E's own normals (no padding)
  int column[4] = {-1, -1, -1, -1};  // table column of roll, pitch, yaw, thrust
  bool ready = false;     // a flat rank-4 table with N <= kMaxFacetRotors
  // roll, pitch, yaw, thrust in table order, P zero on other axes: P d over the table's
  bool mix_exact = false;  // columns (prioritized_mix's test) is mix's sum, bit for bit
};

namespace detail {

MIXER_INLINE constexpr float det3(float a0, float a1, float a2, float b0, float b1, float b2,
                                  float c0, float c1, float c2) {
  return a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) + a2 * (b0 * c1 - b1 * c0);
}

// The unit normal to a, b, c in R^4 (the generalized cross product); false if dependent.
constexpr bool normal_to(const float (&a)[4], const float (&b)[4], const float (&c)[4],
                         float (&n)[4]) {
  n[0] = det3(a[1], a[2], a[3], b[1], b[2], b[3], c[1], c[2], c[3]);
  n[1] = -det3(a[0], a[2], a[3], b[0], b[2], b[3], c[0], c[2], c[3]);
  n[2] = det3(a[0], a[1], a[3], b[0], b[1], b[3], c[0], c[1], c[3]);
  n[3] = -det3(a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]);
  const float norm = sqrt_strict(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] + n[3] * n[3]);
  if (!(norm > kDependentNormal)) return false;
  int first = 0;  // the sign that makes the first clear component positive: one per slab
  while (first < 3 && !(n[first] > kSameNormal || n[first] < -kSameNormal)) ++first;
  const float s = n[first] < 0.0f ? -1.0f / norm : 1.0f / norm;
  for (float& v : n) v *= s;
  return true;
}

template <int N>
constexpr void add_normal(ZonotopeFacets<N>& z, int from, const float (&a)[4],
                          const float (&b)[4], const float (&c)[4]) {
  float n[4] = {};
  if (!normal_to(a, b, c, n)) return;
  for (int k = from; k < z.begin[4]; ++k) {
    bool same = true;
    for (int j = 0; j < 4; ++j) {
      const float d = z.n[j][k] - n[j];
      same &= d < kSameNormal && d > -kSameNormal;
    }
    if (same) return;
  }
  for (int j = 0; j < 4; ++j) z.n[j][z.begin[4]] = n[j];
  ++z.begin[4];
}

}  // namespace detail

// columns: E by column (dim N x M); mix_columns: P by column; axes: the table's (dim M).
// Into z, in place (no temporary); constexpr, roots by sqrt_strict. ready only for a table
// with roll, pitch, yaw and thrust (any other axis all zero) whose E has rank 4.
template <int N, int M>
constexpr void make_zonotope_facets(const float (&columns)[N][M],
                                    const float (&mix_columns)[M][N], const Axis (&axes)[M],
                                    ZonotopeFacets<N>& z) {
  constexpr int K = ZonotopeFacets<N>::K;
  for (int k = 0; k < K; ++k) {  // zero in place, the padding normals included
    for (int j = 0; j < 4; ++j) z.n[j][k] = 0.0f;
    z.lower[k] = z.upper[k] = 0.0f;
    z.yaw_pos[k] = z.yaw_neg[k] = z.thrust_pos[k] = z.thrust_neg[k] = z.thrust_inv[k] = 0.0f;
    for (int i = 0; i < N; ++i) z.term[i][k] = 0.0f;
    z.pos[k] = z.neg[k] = z.unclear[k] = 0u;
  }
  for (int& b : z.begin) b = 0;
  for (int& c : z.column) c = -1;
  z.ready = z.mix_exact = false, z.e_end = 0;
  const Axis order[4] = {Axis::Roll, Axis::Pitch, Axis::Yaw, Axis::Thrust};
  bool flat = N >= 3 && N <= kMaxFacetRotors;
  for (int j = 0; j < M; ++j) {
    int a = -1;
    for (int k = 0; k < 4; ++k) a = axes[j] == order[k] && z.column[k] < 0 ? k : a;
    if (a >= 0) z.column[a] = j;
    for (int i = 0; i < N && a < 0; ++i) flat &= columns[i][j] == 0.0f;
  }
  for (int k = 0; k < 4; ++k) flat &= z.column[k] >= 0;
  if (!flat) return;
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < N; ++i) z.mix[k][i] = mix_columns[z.column[k]][i];
  bool exact = z.column[0] < z.column[1] && z.column[1] < z.column[2] && z.column[2] < z.column[3];
  for (int j = 0; j < M; ++j) {
    const bool own = j == z.column[0] || j == z.column[1] || j == z.column[2] || j == z.column[3];
    for (int i = 0; i < N && !own; ++i) exact &= mix_columns[j][i] == 0.0f;
  }
  float unit[N][4] = {};  // directions only: the normals do not depend on the lengths
  for (int i = 0; i < N; ++i) {
    float norm = 0.0f;
    for (int k = 0; k < 4; ++k) z.g[i][k] = columns[i][z.column[k]];
    for (int k = 0; k < 4; ++k) norm += z.g[i][k] * z.g[i][k];
    norm = sqrt_strict(norm);
    for (int k = 0; k < 4; ++k) unit[i][k] = norm > 0.0f ? z.g[i][k] / norm : 0.0f;
  }
  const float e_yaw[4] = {0.0f, 0.0f, 1.0f, 0.0f}, e_thrust[4] = {0.0f, 0.0f, 0.0f, 1.0f};
  for (int i = 0; i < N; ++i)
    for (int j = i + 1; j < N; ++j) detail::add_normal(z, z.begin[0], unit[i], unit[j], e_yaw);
  z.begin[1] = z.begin[2] = z.begin[3] = z.begin[4] = (z.begin[4] + 3) / 4 * 4;
  for (int i = 0; i < N; ++i)
    for (int j = i + 1; j < N; ++j)
      for (int k = j + 1; k < N; ++k) detail::add_normal(z, z.begin[1], unit[i], unit[j], unit[k]);
  z.e_end = z.begin[4];
  z.begin[2] = z.begin[3] = z.begin[4] = (z.begin[4] + 3) / 4 * 4;
  for (int i = 0; i < N; ++i)
    for (int j = i + 1; j < N; ++j) detail::add_normal(z, z.begin[2], unit[i], unit[j], e_thrust);
  z.begin[3] = z.begin[4] = (z.begin[4] + 3) / 4 * 4;
  for (int i = 0; i < N; ++i) detail::add_normal(z, z.begin[3], unit[i], e_yaw, e_thrust);
  z.begin[4] = (z.begin[4] + 3) / 4 * 4;
  for (int k = 0; k < z.begin[4]; ++k) {
    for (int i = 0; i < N; ++i) {
      const float c = z.n[0][k] * z.g[i][0] + z.n[1][k] * z.g[i][1] + z.n[2][k] * z.g[i][2] +
                      z.n[3][k] * z.g[i][3];
      z.term[i][k] = c < kInSlabFace && c > -kInSlabFace ? 0.0f : c;
      const float size = z.term[i][k] < 0.0f ? -z.term[i][k] : z.term[i][k];
      const auto bit = static_cast<std::uint16_t>(1u << i);
      if (size > kInFace && size < kOffFace) z.unclear[k] |= bit;
      if (size >= kOffFace) (z.term[i][k] > 0.0f ? z.pos[k] : z.neg[k]) |= bit;
    }
    z.yaw_pos[k] = z.n[2][k] > 0.0f ? z.n[2][k] : 0.0f;
    z.yaw_neg[k] = z.n[2][k] < 0.0f ? z.n[2][k] : 0.0f;
    z.thrust_pos[k] = z.n[3][k] > 0.0f ? z.n[3][k] : 0.0f;
    z.thrust_neg[k] = z.n[3][k] < 0.0f ? z.n[3][k] : 0.0f;
    const bool crosses = z.n[3][k] > kParallelRay || z.n[3][k] < -kParallelRay;
    z.thrust_inv[k] = crosses ? 1.0f / z.n[3][k] : 0.0f;  // as the cycle would divide
  }
  // rank 4: some slab normal to three motors is crossed by a fourth (three motors of a table
  // with a zero axis, PX4's tri_y padded with a zero yaw column, give a normal that none
  // crosses: the zonotope is flat and its ray casts have no slab to stop them)
  bool crossed = false;
  for (int k = z.begin[1]; k < z.begin[2]; ++k)
    for (int i = 0; i < N; ++i) crossed |= z.term[i][k] != 0.0f;
  z.ready = crossed, z.mix_exact = crossed && exact;
}

MIXER_FP_STRICT_END
}  // namespace mixer
