// Refactorization of the bounded simplex (bounded_simplex.hpp): the tableau B^-1 A and the
// basic variables recomputed from A itself for the current basis, by Gaussian elimination
// with partial pivoting (rows indexed, not swapped), so that the rounding a float32 tableau
// gathers over its pivots is dropped. The prioritized allocator calls it after every level,
// before that level's optimum is read and fixed (prioritized.hpp). Row p then holds basis[p].
#pragma once

#include "mixer/bounded_simplex.hpp"
#include "mixer/fp_strict.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

// A basis whose pivot falls below this (after partial pivoting) is left as it was.
inline constexpr float kRefactorPivot = 1e-6f;

// False (tableau unchanged) if the basis is numerically singular; nothing to do without a
// pivot since the last call (bound flips keep the tableau). For A x = 0.
template <int R, int C>
bool simplex_refactor(Simplex<R, C>& s) {
  if (!s.pivoted) return true;  // nothing gathered since the last one
  s.pivoted = false;
  const int rows = s.rows < R ? s.rows : R;  // (rows <= R always; said for the compiler)
  float t[R][C];
  int row_of[R];  // the row of t that holds basis[p] (no row swaps)
  bool used[R] = {};
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < s.cols; ++j) t[i][j] = s.a[i][j];
  }
  for (int p = 0; p < rows; ++p) {
    const int q = s.basis[p];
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
    for (int j = 0; j < s.cols; ++j) t[best][j] *= inverse;
    for (int i = 0; i < rows; ++i) {
      const float factor = t[i][q];
      if (i == best || factor == 0.0f) continue;
      for (int j = 0; j < s.cols; ++j) t[i][j] -= factor * t[best][j];
      t[i][q] = 0.0f;
    }
    t[best][q] = 1.0f;
  }
  for (int p = 0; p < rows; ++p) {
    const float(&row)[C] = t[row_of[p]];
    float value = 0.0f;
    for (int j = 0; j < s.cols; ++j) {
      value -= s.basic[j] ? 0.0f : row[j] * s.x[j];
    }
    s.x[s.basis[p]] = value;
    for (int j = 0; j < s.cols; ++j) s.t[p][j] = row[j];
  }
  return true;
}

MIXER_FP_STRICT_END
}  // namespace mixer
