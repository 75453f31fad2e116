// A dense r x r linear solve (r <= S, S small) by Gaussian elimination with partial
// pivoting, in place: the closed form's free motors (facet_fiber.hpp, by their normal
// equations) and its guessed active rows (tiebreak_one_row.hpp). No heap, no iteration
// beyond r.
#pragma once

#include "mixer/fp_strict.hpp"
#include "mixer/vectors.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {
namespace detail {

inline constexpr float kSmallPivot = 1e-6f;  // |pivot| below: the rows are dependent

// |v| by clearing the sign bit (one instruction: andps, vabs), where v < 0 ? -v : v took a
// compare and a branch: the same value but the sign of a zero, which no comparison sees
MIXER_INLINE constexpr float magnitude(float v) { return __builtin_fabsf(v); }

// m x = b for the leading r x r block (r <= S); false (m, b spoiled) when a pivot is below
// kSmallPivot. Only the columns still read, c to r, are swapped (those before c are never
// read again).
template <int S>
bool solve_small(float (&m)[S][S], float (&b)[S], int r, float (&x)[S]) {
  for (int c = 0; c < r; ++c) {
    int p = c;
    for (int i = c + 1; i < r; ++i) {
      p = magnitude(m[i][c]) > magnitude(m[p][c]) ? i : p;
    }
    if (!(magnitude(m[p][c]) > kSmallPivot)) return false;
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
      p = magnitude(m[i][c]) > magnitude(m[p][c]) ? i : p;
    }
    if (!(magnitude(m[p][c]) > kSmallPivot)) return false;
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

// y: the outputs of the n free motors with sum_p gu[p] y_p = rest (gu: their generators),
// by their normal equations (n known to the compiler: unrolled); false if singular or the
// residual is above tolerance (facet_fiber.hpp's free motors).
template <int n>
MIXER_INLINE bool normal_solve(const float* const (&gu)[4], const float (&rest)[4],
                               float tolerance, float (&y)[3]) {
  float m[3][3] = {}, b[3] = {};
#if defined(__SSE2__) && !defined(MIXER_PORTABLE_ONLY)
  if constexpr (n == 3) {  // the 9 sums 3 at a time: lanes of the same products, same order
    const __m128 g0 = _mm_loadu_ps(gu[0]), g1 = _mm_loadu_ps(gu[1]), g2 = _mm_loadu_ps(gu[2]);
    __m128 t[4] = {g0, g1, g2, _mm_setzero_ps()};  // t[j] = (gu[0][j], gu[1][j], gu[2][j], 0)
    _MM_TRANSPOSE4_PS(t[0], t[1], t[2], t[3]);
    __m128 diag = _mm_setzero_ps(), off = diag, right = diag;  // m_pp; m_01, m_12, m_20; b_p
    for (int j = 0; j < 4; ++j) {
      const __m128 next = _mm_shuffle_ps(t[j], t[j], _MM_SHUFFLE(3, 0, 2, 1));
      const __m128 dd = _mm_mul_ps(t[j], t[j]), od = _mm_mul_ps(t[j], next);
      const __m128 rd = _mm_mul_ps(t[j], _mm_set1_ps(rest[j]));
      diag = j == 0 ? dd : _mm_add_ps(diag, dd);
      off = j == 0 ? od : _mm_add_ps(off, od);
      right = j == 0 ? rd : _mm_add_ps(right, rd);
    }
    alignas(16) float d[4], o[4], r[4];
    _mm_store_ps(d, diag), _mm_store_ps(o, off), _mm_store_ps(r, right);
    m[0][0] = d[0], m[1][1] = d[1], m[2][2] = d[2];
    m[0][1] = m[1][0] = o[0], m[1][2] = m[2][1] = o[1], m[0][2] = m[2][0] = o[2];
    b[0] = r[0], b[1] = r[1], b[2] = r[2];
    if (!solve_rows<3>(m, b, y)) return false;
    __m128 e = _mm_xor_ps(_mm_loadu_ps(rest), _mm_set1_ps(-0.0f));  // -rest, by axis
    e = _mm_add_ps(e, _mm_mul_ps(g0, _mm_set1_ps(y[0])));
    e = _mm_add_ps(e, _mm_mul_ps(g1, _mm_set1_ps(y[1])));
    e = _mm_add_ps(e, _mm_mul_ps(g2, _mm_set1_ps(y[2])));
    const __m128 met = _mm_and_ps(_mm_cmple_ps(e, _mm_set1_ps(tolerance)),
                                  _mm_cmpge_ps(e, _mm_set1_ps(-tolerance)));
    return _mm_movemask_ps(met) == 0xf;
  }
#endif
#pragma GCC unroll 3
  for (int p = 0; p < n; ++p) {
    const float* gp = gu[p];
#pragma GCC unroll 3
    for (int q = p; q < n; ++q) {  // symmetric: the same products, summed in the same order
      const float* gq = gu[q];
      m[p][q] = m[q][p] = ((gp[0] * gq[0] + gp[1] * gq[1]) + gp[2] * gq[2]) + gp[3] * gq[3];
    }
    b[p] = ((gp[0] * rest[0] + gp[1] * rest[1]) + gp[2] * rest[2]) + gp[3] * rest[3];
  }
  if (!solve_rows<n>(m, b, y)) return false;
  bool met = true;
#pragma GCC unroll 4
  for (int j = 0; j < 4; ++j) {
    float e = -rest[j];
#pragma GCC unroll 3
    for (int p = 0; p < n; ++p) e += gu[p][j] * y[p];
    met &= e <= tolerance && e >= -tolerance;
  }
  return met;
}

}  // namespace detail
MIXER_FP_STRICT_END
}  // namespace mixer
