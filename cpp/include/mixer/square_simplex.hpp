// The bounded primal simplex of the square allocator (prioritized_square.hpp): 4 variables
// x = (sigma_att, sigma_yaw, sigma_force, t) and the N motor rows r = C x as the others,
// every one between two bounds (lb = ub: fixed, a stopped rotor's row). The tableau writes
// each basic variable through the 4 nonbasic ones (N x 4: a pivot is 4 N products), so the
// whole LP is smaller than the general one's (prioritized.hpp) by the N motor columns.
// A nonbasic variable may sit between its bounds (t at the start, prioritized_square.hpp):
// priced both ways, it leaves there only onto a bound or into the basis.
// Values are refreshed from C after each level (square_refresh.hpp): the tableau's
// rounding reaches the pricing, never the answer. Dantzig's rule, Bland's after a degenerate step:
// no cycling on the vertices a stopped rotor or uniform limits make. No heap; capped.
#pragma once

#include <cmath>

#include "mixer/fp_strict.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {
namespace detail {

// |tableau entry| at or below: no pivot on it, no price. The entries are O(1) (C = P A
// with unit columns); exact zeros round to about 1e-7.
inline constexpr float kSquarePivot = 1e-5f;
inline constexpr int kSquareIterationCap = 48;  // pivots and bound flips per cycle

template <int N>
struct SquareLp {
  static constexpr int V = N + 4;  // x (4), then the motor rows r_i = C_i x
  float c[N][4];                   // C, by motor
  float t[N][4];                   // basic of row b = sum_k t[b][k] (nonbasic of column k)
  float lb[V], ub[V], v[V];
  int head[N];  // the basic variable of each row
  int non[4];   // the nonbasic variable of each column
  int row_of[4];  // the row of each x while basic, else -1
  int col_of[4];  // the column of each x while nonbasic, else -1
  int left = kSquareIterationCap;
  bool pivoted = false;  // since the last square_refresh (a bound flip leaves t as it is)
};

// |a| as a sign mask (one instruction): a < 0 ? -a : a must keep -0 and costs a compare
// and a branch or blend; every use compares sizes, where -0 and 0 are equal.
inline float square_abs(float a) { return std::fabs(a); }

// The nonbasic of column col enters, the basic of row `row` leaves.
template <int N>
void square_pivot(SquareLp<N>& s, int row, int col) {
  const float inv = 1.0f / s.t[row][col];
  float r[4];
  for (int k = 0; k < 4; ++k) r[k] = -s.t[row][k] * inv;
  r[col] = inv;
  for (int b = 0; b < N; ++b) {
    const float f = s.t[b][col];
    s.t[b][col] = 0.0f;  // then f r[col] = f / pivot: the entering variable's coefficient
    for (int k = 0; k < 4; ++k) s.t[b][k] += f * r[k];
  }
  for (int k = 0; k < 4; ++k) s.t[row][k] = r[k];
  s.pivoted = true;
  const int h = s.head[row], q = s.non[col];
  s.head[row] = q;
  s.non[col] = h;
  if (h < 4) s.row_of[h] = -1, s.col_of[h] = col;
  if (q < 4) s.row_of[q] = row, s.col_of[q] = -1;
}

// Optimizes sense * v[var] (sense = +-1) from the current basis. False when the iteration
// cap struck.
template <int N>
bool square_optimize(SquareLp<N>& s, int var, float sense) {
  bool bland = false;  // Dantzig's rule until a degenerate step, then Bland's
  for (;;) {
    const int at = s.row_of[var];
    int col = s.col_of[var];  // the entering column: var's own if nonbasic, else -1 (none yet)
    float dir = sense;        // the entering variable's direction
    if (at < 0) {             // var nonbasic: its own column is the only reduced cost (sense)
      if (!(sense > 0.0f ? s.v[var] < s.ub[var] : s.v[var] > s.lb[var])) return true;
    } else {
      float best = 0.0f;  // |reduced cost| of col
      for (int k = 0; k < 4; ++k) {
        const int w = s.non[k];
        const float c = sense * s.t[at][k], size = square_abs(c);
        if (!(size > kSquarePivot) || !(c > 0.0f ? s.v[w] < s.ub[w] : s.v[w] > s.lb[w])) continue;
        if (col < 0 || (bland ? w < s.non[col] : size > best)) {
          col = k, best = size, dir = c > 0.0f ? 1.0f : -1.0f;
        }
      }
      if (col < 0) return true;
    }
    if (--s.left < 0) return false;
    const int q = s.non[col];
    float step = dir > 0.0f ? s.ub[q] - s.v[q] : s.v[q] - s.lb[q];
    int row = -1;
    float pivot = 0.0f;
    for (int b = 0; b < N; ++b) {
      const float a = s.t[b][col] * dir, size = square_abs(a);
      if (size <= kSquarePivot) continue;
      const int h = s.head[b];
      float room = ((a > 0.0f ? s.ub[h] : s.lb[h]) - s.v[h]) / a;
      room = room > 0.0f ? room : 0.0f;
      if (room < step || (room == step && row >= 0 && size > pivot)) {
        step = room, row = b, pivot = size;
      }
    }
    const float move = dir * step;  // dir = +-1: t dir step = t move, exactly
    s.v[q] += move;
    for (int b = 0; b < N; ++b) s.v[s.head[b]] += s.t[b][col] * move;
    bland |= !(step > 0.0f);
    if (row < 0) {  // a bound flip: the basis stays; var itself on its bound: the optimum
      s.v[q] = dir > 0.0f ? s.ub[q] : s.lb[q];
      if (q == var) return true;
      continue;
    }
    const int h = s.head[row];
    s.v[h] = s.t[row][col] * dir > 0.0f ? s.ub[h] : s.lb[h];
    square_pivot(s, row, col);
  }
}

// The optimal face of the level just solved (sense * v[var] at its optimum, the tableau
// refreshed): every nonbasic whose reduced cost is not zero stays on the bound it sits on
// (only so does the level keep its optimum): exact data, not the rounded optimum. "Not
// zero": above kSquareFace of the largest reduced cost, since the rounding of an exact 0
// grows with the row (1e-6 of it on NFX6 with a rotor stopped).
inline constexpr float kSquareFace = 1e-5f;
template <int N>
void square_fix(SquareLp<N>& s, int var) {
  const int at = s.row_of[var];
  if (at < 0) return;  // nonbasic: only its own column costs, and the caller fixes var itself
  const float(&cost)[4] = s.t[at];  // the reduced costs up to their sign (sense = +-1)
  float largest = 1.0f;
  for (const float c : cost) largest = square_abs(c) > largest ? square_abs(c) : largest;
  for (int k = 0; k < 4; ++k) {
    const int w = s.non[k];
    if (square_abs(cost[k]) > kSquareFace * largest) s.lb[w] = s.ub[w] = s.v[w];
  }
}

}  // namespace detail
MIXER_FP_STRICT_END
}  // namespace mixer
