// The tie-break's active set (least_distance.hpp): its rows Z_i and -Z_i read in place
// from the null space (null_space.hpp) and the limits, not copied; the Cholesky factor of
// the active rows' Gram matrix kept row by row, so that after an append or a drop only the
// rows from the first changed one are computed again, the same floats a full
// factorization gives. No heap.
#pragma once

#include <cstdint>

#include "mixer/fp_strict.hpp"
#include "mixer/null_space.hpp"
#include "mixer/square_root.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

template <int N>
struct DualActiveSet {
  static_assert(2 * N <= 32, "one bit per row in is_active");
  // Rows r: row r . w >= bound r (dim k); row i is Z_i . w >= lo_i - p_i, row N + i is
  // -Z_i . w >= p_i - hi_i (row_motor, row_sign, row_bound): read from the null space and
  // the limits, not copied (a copy was 2 N x (N + 1) floats of stack).
  const NullSpace<N>* space = nullptr;
  const float* lo = nullptr;
  const float* hi = nullptr;
  const float* p = nullptr;
  std::uint32_t is_active = 0u;  // bit r: row r active (2 N <= 32 rows)
  std::int8_t active[N];  // the active rows, at most k
  float mult[N];        // their multipliers (>= 0)
  // Cholesky factor L of the active rows' Gram matrix, row a (a + 1 entries) at a (a + 1) / 2.
  // Row a depends on active rows 0..a only: rows before an append or a drop stay as they
  // were, the same floats a full refactorization gives, so only rows from `factored` on are
  // computed again.
  float factor[N * (N + 1) / 2];
  int factored = 0;     // leading active rows whose factor rows are current
  int size = 0;
  int k = 0;
};

namespace detail {

// The motor of row r and the sign of its entries (+1: Z_i, -1: -Z_i). A product by -1 is
// an exact negation: sign * Z_i are the floats a stored copy of -Z_i would hold.
template <int N>
int row_motor(int r) {
  return r < N ? r : r - N;
}
template <int N>
float row_sign(int r) {
  return r < N ? 1.0f : -1.0f;
}
template <int N>
float row_bound(const DualActiveSet<N>& q, int r) {
  return r < N ? q.lo[r] - q.p[r] : q.p[r - N] - q.hi[r - N];
}
template <int N>
bool row_active(const DualActiveSet<N>& q, int r) {
  return ((q.is_active >> r) & 1u) != 0u;
}
template <int N>
void set_active(DualActiveSet<N>& q, int r, bool active) {
  q.is_active = active ? (q.is_active | (1u << r)) : (q.is_active & ~(1u << r));
}

// r = (C_A C_A^T)^-1 C_A v, v row `add`, by the Cholesky factor of the active rows' Gram
// matrix (rows from q.factored on computed here); false if the rows are dependent (cannot
// happen: a dependent row is never added).
template <int N>
bool active_solve(DualActiveSet<N>& q, int add, float (&r)[N]) {
  const float(&z)[N][N] = q.space->z;
  for (int a = q.factored; a < q.size; ++a) {
    const int ia = row_motor<N>(q.active[a]);
    const float sa = row_sign<N>(q.active[a]);
    float* la = q.factor + a * (a + 1) / 2;
    for (int b = 0; b <= a; ++b) {
      const int ib = row_motor<N>(q.active[b]);
      const float sb = row_sign<N>(q.active[b]);
      const float* lb = q.factor + b * (b + 1) / 2;
      float sum = 0.0f;
      for (int c = 0; c < q.k; ++c) sum += (sa * z[c][ia]) * (sb * z[c][ib]);
      for (int e = 0; e < b; ++e) sum -= la[e] * lb[e];
      if (a == b && !(sum > 0.0f)) return false;
      la[b] = a == b ? square_root(sum) : sum / lb[b];
    }
    q.factored = a + 1;
  }
  const int iv = row_motor<N>(add);
  const float sv = row_sign<N>(add);
  for (int a = 0; a < q.size; ++a) {  // L y = C_A v, then L^T r = y
    const int ia = row_motor<N>(q.active[a]);
    const float sa = row_sign<N>(q.active[a]);
    const float* la = q.factor + a * (a + 1) / 2;
    float sum = 0.0f;
    for (int c = 0; c < q.k; ++c) sum += (sa * z[c][ia]) * (sv * z[c][iv]);
    for (int e = 0; e < a; ++e) sum -= la[e] * r[e];
    r[a] = sum / la[a];
  }
  for (int a = q.size - 1; a >= 0; --a) {
    float sum = r[a];
    for (int e = a + 1; e < q.size; ++e) sum -= q.factor[e * (e + 1) / 2 + a] * r[e];
    r[a] = sum / q.factor[a * (a + 1) / 2 + a];
  }
  return true;
}

}  // namespace detail

MIXER_FP_STRICT_END
}  // namespace mixer
