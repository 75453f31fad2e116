// Refactorization of the bounded simplex (bounded_simplex.hpp): the tableau B^-1 A and the
// basic variables recomputed from A itself for the current basis, by Gaussian elimination
// with partial pivoting (rows indexed, not swapped), so that the rounding a float32 tableau
// gathers over its pivots is dropped. The prioritized allocator calls it after every level,
// before that level's optimum is read and fixed (prioritized.hpp). Row p then holds basis[p].
#pragma once

#include "mixer/bounded_simplex.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/small_solve.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// A basis whose pivot falls below this (after partial pivoting) is left as it was.
inline constexpr float kRefactorPivot = 1e-6f;
inline constexpr float kRefineReach = 1.0f;  // a larger refinement step is not taken

// A[i][j] (Simplex::e): the same product sign * entry as phase 1 made of the loaded row.
template <int R, int C>
float simplex_a(const Simplex<R, C>& s, int i, int j) {
  if (j >= s.artificial) return j - s.artificial == i ? 1.0f : 0.0f;
  const float v = j < s.motors ? s.e[j][s.e_column[i]] : (j == s.at[i] ? s.value[i] : 0.0f);
  return v * s.sign[i];
}

namespace detail {

// a b = hi + lo exactly (Dekker's product: float32 halves of 12 bits, no fused multiply-add).
inline void exact_product(float a, float b, float& hi, float& lo) {
  constexpr float kSplit = 4097.0f;  // 2^12 + 1
  const float ca = kSplit * a, cb = kSplit * b;
  const float ah = ca - (ca - a), bh = cb - (cb - b);
  const float al = a - ah, bl = b - bh;
  hi = a * b;
  lo = ((ah * bh - hi) + ah * bl + al * bh) + al * bl;
}

// A sum of products a b kept as hi + lo (Knuth's two-sum over exact_product): accurate
// where the terms cancel, to the float32 rounding of the sum itself.
struct ExactSum {
  float sum = 0.0f;
  float error = 0.0f;
  void add(float a, float b) {
    if (a == 0.0f || b == 0.0f) return;  // an exact 0 (a motor at 0, a zero entry)
    float p, e;
    exact_product(a, b, p, e);
    const float t = sum + p;
    const float z = t - sum;
    error += ((sum - (t - z)) + (p - z)) + e;
    sum = t;
  }
  float value() const { return sum + error; }
};

// Row i of A x as an ExactSum: the residual to its own rounding (dim C).
template <int R, int C>
float exact_residual(const Simplex<R, C>& s, int i) {
  ExactSum sum;
  for (int j = 0; j < s.cols; ++j) sum.add(simplex_a(s, i, j), s.x[j]);
  return sum.value();
}

}  // namespace detail

// Iterative refinement of the basic values: B dx = A x with that residual exact to float32
// (detail::exact_residual), x_B -= dx. A basis of condition c leaves x_B wrong by c times
// the rounding when solved in working precision alone (13- and 16-rotor rings: c ~ 1e4, a
// level's value 1e-3 off); with the residual exact the error falls to the rounding of x itself.
template <int R, int C>
void simplex_refine(Simplex<R, C>& s) {
  const int rows = s.rows < R ? s.rows : R;
  float b[R][R] = {};
  float r[R] = {};
  float dx[R] = {};
  for (int i = 0; i < rows; ++i) {
    r[i] = detail::exact_residual(s, i);
    for (int p = 0; p < rows; ++p) b[i][p] = simplex_a(s, i, s.basis[p]);
  }
  if (!detail::solve_small(b, r, rows, dx)) return;
  bool small = true;  // a correction, not a new point (and no NaN from an overflowed split)
  for (int p = 0; p < rows; ++p) small &= dx[p] < kRefineReach && dx[p] > -kRefineReach;
  for (int p = 0; p < rows && small; ++p) s.x[s.basis[p]] -= dx[p];
}

namespace detail {

// Gauss-Jordan elimination with partial pivoting of rows [0, rows) of t, columns [0,
// cols): step p pivots on column column[p] in the row row_of[p] it chooses (no row swaps).
// False (t partly eliminated) if the basis is numerically singular. A column's entries
// change only with its own and the pivot column's, so the basic columns alone decide the
// pivots and the verdict, with the same floats as the whole tableau.
template <int R, int W>
bool refactor_eliminate(float (&t)[R][W], int rows, int cols, const int (&column)[R],
                        int (&row_of)[R]) {
  bool used[R] = {};
  for (int p = 0; p < rows; ++p) {
    const int q = column[p];
    int best = -1;
    float size = -1.0f;
    for (int i = 0; i < rows; ++i) {
      const float v = t[i][q] < 0.0f ? -t[i][q] : t[i][q];
      best = !used[i] && v > size ? i : best;
      size = best == i ? v : size;
    }
    if (best < 0) return false;  // every candidate NaN: singular, as below
    const float pivot = t[best][q];
    if (!(pivot > kRefactorPivot || pivot < -kRefactorPivot)) return false;
    used[best] = true;
    row_of[p] = best;
    const float inverse = 1.0f / pivot;
    for (int j = 0; j < cols; ++j) t[best][j] *= inverse;
    for (int i = 0; i < rows; ++i) {
      const float factor = t[i][q];
      if (i == best || factor == 0.0f) continue;
      for (int j = 0; j < cols; ++j) t[i][j] -= factor * t[best][j];
      t[i][q] = 0.0f;
    }
    t[best][q] = 1.0f;
  }
  return true;
}

// simplex_refactor's elimination: first on the basis B alone (R x R), which decides
// whether it is singular without touching the tableau; then on A in s.t itself, whose
// rows are put in basis order in place. No copy of the tableau on the stack. Out of line:
// its frame is gone before simplex_refine's system is on the stack.
template <int R, int C>
MIXER_NOINLINE bool refactor_basis(Simplex<R, C>& s) {
  const int rows = s.rows < R ? s.rows : R;  // (rows <= R always; said for the compiler)
  int row_of[R];  // the row of the elimination that holds basis[p]
  int column[R];
  {
    float b[R][R];
    for (int p = 0; p < rows; ++p) column[p] = p;
    for (int i = 0; i < rows; ++i) {
      for (int p = 0; p < rows; ++p) b[i][p] = simplex_a(s, i, s.basis[p]);
    }
    if (!refactor_eliminate(b, rows, rows, column, row_of)) return false;
  }
  for (int p = 0; p < rows; ++p) column[p] = s.basis[p];
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < s.cols; ++j) s.t[i][j] = simplex_a(s, i, j);
  }
  refactor_eliminate(s.t, rows, s.cols, column, row_of);  // the same pivots: true
  for (int p = 0; p < rows; ++p) {
    const float(&row)[C] = s.t[row_of[p]];
    float value = 0.0f;
    for (int j = 0; j < s.cols; ++j) {
      value -= s.basic[j] ? 0.0f : row[j] * s.x[j];
    }
    s.x[s.basis[p]] = value;
  }
  bool placed[R] = {};  // row p of s.t becomes row row_of[p], cycle by cycle
  for (int start = 0; start < rows; ++start) {
    if (placed[start] || row_of[start] == start) continue;
    float first[C];
    for (int j = 0; j < s.cols; ++j) first[j] = s.t[start][j];
    int p = start;
    for (int n = 0; n < rows; ++n) {  // a cycle has at most `rows` members
      placed[p] = true;
      const int from = row_of[p];
      const float(&source)[C] = from == start ? first : s.t[from];
      for (int j = 0; j < s.cols; ++j) s.t[p][j] = source[j];
      if (from == start) break;
      p = from;
    }
  }
  return true;
}

}  // namespace detail

// False (tableau unchanged) if the basis is numerically singular; nothing to do without a
// pivot since the last call (bound flips keep the tableau). For A x = 0. refine: x_B then
// refined once (simplex_refine).
template <int R, int C>
bool simplex_refactor(Simplex<R, C>& s, bool refine = false) {
  if (!s.pivoted) return true;  // nothing gathered since the last one
  s.pivoted = false;
  if (!detail::refactor_basis(s)) return false;
  if (refine) simplex_refine(s);
  return true;
}

MIXER_FP_STRICT_END
}  // namespace mixer
