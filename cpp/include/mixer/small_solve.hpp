// A dense r x r linear solve (r <= S, S small) by Gaussian elimination with partial
// pivoting, in place: the closed form's free motors (facet_fiber.hpp) and its guessed
// active rows (tiebreak_one_row.hpp). No heap, no iteration beyond r.
#pragma once

#include "mixer/fp_strict.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {
namespace detail {

inline constexpr float kSmallPivot = 1e-6f;  // |pivot| below: the rows are dependent

// m x = b for the leading r x r block (r <= S); false (m, b spoiled) when a pivot is below
// kSmallPivot. Only the columns still read, c to r, are swapped (those before c are never
// read again).
template <int S>
bool solve_small(float (&m)[S][S], float (&b)[S], int r, float (&x)[S]) {
  for (int c = 0; c < r; ++c) {
    int p = c;
    for (int i = c + 1; i < r; ++i) {
      p = (m[i][c] < 0.0f ? -m[i][c] : m[i][c]) > (m[p][c] < 0.0f ? -m[p][c] : m[p][c]) ? i : p;
    }
    if (!(m[p][c] > kSmallPivot || m[p][c] < -kSmallPivot)) return false;
    for (int j = c; j < r && p != c; ++j) {
      const float t = m[c][j];
      m[c][j] = m[p][j], m[p][j] = t;
    }
    const float t = b[c];
    b[c] = b[p], b[p] = t;
    for (int i = c + 1; i < r; ++i) {
      const float f = m[i][c] / m[c][c];
      for (int j = c; j < r; ++j) m[i][j] -= f * m[c][j];
      b[i] -= f * b[c];
    }
  }
  for (int c = r - 1; c >= 0; --c) {
    float sum = b[c];
    for (int j = c + 1; j < r; ++j) sum -= m[c][j] * x[j];
    x[c] = sum / m[c][c];
  }
  return true;
}

// solve_small for r = R known to the compiler (the closed form's solves of 1 to 3 rows),
// unrolled: the same operations in the same order, so it rounds as solve_small does.
template <int R, int S>
MIXER_INLINE bool solve_rows(float (&m)[S][S], float (&b)[S], float (&x)[S]) {
  static_assert(R >= 0 && R <= S, "block inside m");
#pragma GCC unroll 4
  for (int c = 0; c < R; ++c) {
    int p = c;
#pragma GCC unroll 4
    for (int i = c + 1; i < R; ++i) {
      p = (m[i][c] < 0.0f ? -m[i][c] : m[i][c]) > (m[p][c] < 0.0f ? -m[p][c] : m[p][c]) ? i : p;
    }
    if (!(m[p][c] > kSmallPivot || m[p][c] < -kSmallPivot)) return false;
    if (p != c) {
#pragma GCC unroll 4
      for (int j = c; j < R; ++j) {
        const float t = m[c][j];
        m[c][j] = m[p][j], m[p][j] = t;
      }
      const float t = b[c];
      b[c] = b[p], b[p] = t;
    }
#pragma GCC unroll 4
    for (int i = c + 1; i < R; ++i) {
      const float f = m[i][c] / m[c][c];
#pragma GCC unroll 4
      for (int j = c; j < R; ++j) m[i][j] -= f * m[c][j];
      b[i] -= f * b[c];
    }
  }
#pragma GCC unroll 4
  for (int c = R - 1; c >= 0; --c) {
    float sum = b[c];
#pragma GCC unroll 4
    for (int j = c + 1; j < R; ++j) sum -= m[c][j] * x[j];
    x[c] = sum / m[c][c];
  }
  return true;
}

}  // namespace detail
MIXER_FP_STRICT_END
}  // namespace mixer
