// A feasible start for the prioritized allocator's LP (prioritized.hpp) without phase 1,
// when one is at hand (docs/prioritized.md section 3, step 3). The basis is chosen once per
// table: t for the thrust row and, for every other row, a motor column (complete pivoting
// on E, so the basis is as well conditioned as E allows). It holds no scale column, so B
// and B^-1 A depend on the table alone and are stored; per cycle only the scale columns
// (B^-1 times the demand's entries) and the basic values are computed. With every motor
// nonbasic at lo (or else all at hi: reversible rotors), the basic motors solve the
// non-thrust rows: if they land inside their bounds (a symmetric frame with uniform limits:
// all at lo) the basis is feasible, an optimal phase 1 and its artificials' removal in one
// step; otherwise phase 1 runs as before.
#pragma once

#include <cstdint>

#include "mixer/bounded_simplex.hpp"
#include "mixer/fp_strict.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

inline constexpr float kStartTolerance = 1e-6f;  // a basic value this far past a bound: none

// The stored start of one table: R LP rows, C = N + 4 structural columns.
template <int R, int C>
struct CrashBasis {
  float t[R][C] = {};        // B^-1 A without the scale columns (those are zero here)
  float inverse[R][R] = {};  // B^-1, for the scale columns per cycle
  std::int8_t basis[R] = {};
  bool ok = false;           // false: no motor basis (dependent rows), phase 1 always
};

// A: rows x C (the LP rows, scale columns zero), thrust_row: the row of t or -1; t_column:
// t's column. Gauss-Jordan on [A | I]: t pivots in the thrust row, then the largest motor
// entry over the remaining rows and motor columns, until every row has a basic column.
// constexpr: part of a Mixer built at compile time.
template <int R, int C>
constexpr CrashBasis<R, C> make_crash_basis(const float (&a)[R][C], int rows, int thrust_row,
                                            int t_column, int motors) {
  CrashBasis<R, C> c{};
  rows = rows < R ? rows : R;  // (rows <= R always; said for the compiler's bounds check)
  if (thrust_row >= rows || t_column >= C) return c;
  float w[R][C + R] = {};
  bool done[R] = {};
  bool used[C] = {};
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < C; ++j) w[i][j] = a[i][j];
    w[i][C + i] = 1.0f;
  }
  for (int step = 0; step < rows; ++step) {
    int p = -1, q = -1;
    float best = kPivotTolerance;
    if (step == 0 && thrust_row >= 0) {
      p = thrust_row, q = t_column;
    }
    for (int i = 0; i < rows && q != t_column; ++i) {
      for (int j = 0; j < motors && !done[i]; ++j) {
        const float v = w[i][j] < 0.0f ? -w[i][j] : w[i][j];
        if (!used[j] && v > best) best = v, p = i, q = j;
      }
    }
    if (p < 0) return c;  // a row without a motor entry: dependent rows
    const float inverse = 1.0f / w[p][q];
    for (int j = 0; j < C + R; ++j) w[p][j] *= inverse;
    for (int i = 0; i < rows; ++i) {
      const float f = w[i][q];
      for (int j = 0; j < C + R && i != p && f != 0.0f; ++j) w[i][j] -= f * w[p][j];
    }
    done[p] = used[q] = true;
    c.basis[p] = static_cast<std::int8_t>(q);
  }
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < C; ++j) c.t[i][j] = w[i][j];
    for (int k = 0; k < R; ++k) c.inverse[i][k] = w[i][C + k];
  }
  c.ok = true;
  return c;
}

// s holds A in s.t (structural columns, rows s.rows), bounds and x on bounds, as for
// simplex_start(). On success s is a feasible basis with no artificial (A its rows as loaded, s.cols =
// n); false leaves s as it was. Motors: columns [0, first); scales: [first, first + count).
template <int R, int C, int CS>
bool crash_start(const CrashBasis<R, C>& c, Simplex<R, CS>& s, int first, int count) {
  static_assert(CS >= C, "the simplex holds the stored columns");
  if (!c.ok) return false;
  float x[R];
  float t[R][C];
  for (int i = 0; i < s.rows; ++i) {
    for (int j = 0; j < C; ++j) t[i][j] = c.t[i][j];
    for (int g = first; g < first + count; ++g) {
      float v = 0.0f;
      for (int k = 0; k < s.rows; ++k) v += c.inverse[i][k] * s.t[k][g];
      t[i][g] = v;
    }
  }
  bool basic[C] = {};
  for (int i = 0; i < s.rows; ++i) basic[c.basis[i]] = true;
  bool feasible = false;
  for (int side = 0; side < 2 && !feasible; ++side) {  // nonbasic motors at lo, then at hi
    for (int j = 0; j < first; ++j) s.x[j] = side == 0 ? s.lb[j] : s.ub[j];
    feasible = true;
    for (int i = 0; i < s.rows; ++i) {
      float v = 0.0f;
      for (int j = 0; j < C; ++j) v -= basic[j] ? 0.0f : t[i][j] * s.x[j];
      const int b = c.basis[i];
      feasible &= v >= s.lb[b] - kStartTolerance && v <= s.ub[b] + kStartTolerance;
      x[i] = v;
    }
  }
  if (!feasible) {
    for (int j = 0; j < first; ++j) s.x[j] = s.lb[j];  // as simplex_start() expects
    return false;
  }
  for (int i = 0; i < s.rows; ++i) {
    for (int j = 0; j < C; ++j) s.t[i][j] = t[i][j];
    s.sign[i] = 1.0f;  // A: the rows as loaded (simplex_a)
    s.basis[i] = c.basis[i];
    s.x[c.basis[i]] = x[i];
  }
  for (int j = 0; j < C; ++j) s.basic[j] = basic[j];
  s.cols = s.artificial = C;
  s.pivoted = false;
  return true;
}

MIXER_FP_STRICT_END
}  // namespace mixer
