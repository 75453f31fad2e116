// The square allocator's tableau rebuilt from C (square_simplex.hpp): after each level that
// pivoted, G^-1 of the nonbasic rows (4 x 4, the unit rows of nonbasic x's exact) and from
// it every basic row and value, so a level starts from exact data, not from the rounding
// of the pivots before it (which once sent NFX6's levels off their optimum).
#pragma once

#include "mixer/fp_strict.hpp"
#include "mixer/small_solve.hpp"
#include "mixer/square_simplex.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {
namespace detail {

// G^-1 for the rows of the nonbasic variables (a unit row for an x, C_i for a motor row),
// by Gauss-Jordan: a unit row pivots on its own column first (exact: no division, and no
// other row touches it again, so its row of G^-1 is a unit row and only the motor rows are
// stored), then partial pivoting on the motor rows over the columns left; false when a pivot
// is below kSmallPivot.
template <int N>
bool square_inverse(const SquareLp<N>& s, float (&inv)[4][4]) {
  float a[4][8];  // the motor rows of [G | I]: each step is whole-row arithmetic, no row swaps
  int at[4];      // the motor row that pivoted on each free column (that of a basic x)
  int motor[4], m = 0;  // the motor rows, still to pivot
  for (int k = 0; k < 4; ++k) {
    const int w = s.non[k];
    if (w < 4) continue;
    float(&r)[8] = a[m];
    for (int j = 0; j < 4; ++j) r[j] = s.c[w - 4][j], r[4 + j] = 0.0f;
    r[4 + k] = 1.0f;
    for (int j = 0; j < 4; ++j) {  // the unit rows' columns cleared (in the G part, only the
      const int x = s.non[j];      // free columns are read from here on)
      if (x < 4) r[4 + j] = 0.0f - r[x];
    }
    motor[m] = m;
    ++m;
  }
  for (int c = 0, left = m; c < 4; ++c) {
    if (s.col_of[c] >= 0) continue;
    int p = 0;
    for (int i = 1; i < left; ++i) {
      if (square_abs(a[motor[i]][c]) > square_abs(a[motor[p]][c])) p = i;
    }
    const int pr = motor[p];
    if (!(square_abs(a[pr][c]) > kSmallPivot)) return false;
    at[c] = pr, motor[p] = motor[--left], motor[left] = pr;  // the pivoted ones last
    const float d = 1.0f / a[pr][c];  // whole rows (4-wide): columns up to c are read no more
    for (int j = 0; j < 8; ++j) a[pr][j] *= d;
    for (int i = 0; i < m; ++i) {
      const float f = a[i][c];
      if (i == pr) continue;
      for (int j = 0; j < 8; ++j) a[i][j] -= f * a[pr][j];
    }
  }
  for (int k = 0; k < 4; ++k) {  // [P | E] with E G = P, a permutation: G^-1 = P^T E
    const int col = s.col_of[k];
    if (col < 0) {
      for (int j = 0; j < 4; ++j) inv[k][j] = a[at[k]][4 + j];
      continue;
    }
    for (int j = 0; j < 4; ++j) inv[k][j] = 0.0f;
    inv[k][col] = 1.0f;
  }
  return true;
}

// The tableau and the basic values rebuilt from C and the nonbasic values (x = G^-1 v):
// what the pivots rounded is gone. False if the basis is singular. After the last level
// only the values are read (tableau false: t left stale).
template <int N>
bool square_refresh(SquareLp<N>& s, bool tableau = true) {
  if (!s.pivoted) return true;  // t as refreshed; the values off by a flip's rounding only
  s.pivoted = false;
  float inv[4][4], x[4], nonbasic[4];
  if (!square_inverse(s, inv)) return false;
  for (int k = 0; k < 4; ++k) nonbasic[k] = s.v[s.non[k]];
  for (int j = 0; j < 4; ++j) {
    x[j] = s.v[j];  // a nonbasic x: exactly its value (a bound, or t's start)
    if (s.row_of[j] < 0) continue;
    x[j] = 0.0f;
    for (int k = 0; k < 4; ++k) x[j] += inv[j][k] * nonbasic[k];
    s.v[j] = x[j];
  }
  for (int b = 0; b < N; ++b) {
    const int h = s.head[b];
    if (h < 4) {
      for (int k = 0; k < 4 && tableau; ++k) s.t[b][k] = inv[h][k];
      continue;
    }
    const float(&c)[4] = s.c[h - 4];
    if (tableau) {
      for (int k = 0; k < 4; ++k) {
        s.t[b][k] = c[0] * inv[0][k] + c[1] * inv[1][k] + c[2] * inv[2][k] + c[3] * inv[3][k];
      }
    }
    s.v[h] = c[0] * x[0] + c[1] * x[1] + c[2] * x[2] + c[3] * x[3];
  }
  return true;
}

}  // namespace detail
MIXER_FP_STRICT_END
}  // namespace mixer
