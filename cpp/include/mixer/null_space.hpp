// An orthonormal basis Z of the null space of the effectiveness E (M x N): the motor
// output directions that change no command axis, where the prioritized allocator's
// tie-break moves (docs/prioritized.md section 1, least_distance.hpp). Computed once per
// table (PreparedTables), in float32, by Gram-Schmidt with re-orthogonalization: first the
// rows of E (the row space), then the unit vectors e_0.. e_{N-1} against everything so far;
// a unit vector that keeps a part larger than kNullSpaceTolerance adds a column of Z.
// constexpr, so that a Mixer built at compile time holds it (its roots: sqrt_strict, the
// same correctly rounded float at compile time and at run time).
#pragma once

#include "mixer/fp_strict.hpp"
#include "mixer/tables.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

inline constexpr float kNullSpaceTolerance = 1e-3f;  // relative part left: a new direction

template <int N>
struct NullSpace {
  static_assert(N >= 1 && N <= kMaxRotors, "rotor count must be in [1, 16]");
  float z[N][N];     // z[c]: column c of Z (dim N), orthonormal, for c < k
  float row_norm[N];  // |Z_i|, row i of Z (the tie-break's row norms)
  float projector[N][N];  // Z Z^T (symmetric): projector[i] = Z Z_i^T (tiebreak_one_row.hpp)
  int k = 0;         // dimension of the null space, N - rank(E)
};

namespace detail {

// v minus its components along basis[0..count), twice (dim N); returns |v| after.
template <int N>
constexpr float orthogonalize(float (&v)[N], const float (&basis)[N][N], int count) {
  for (int pass = 0; pass < 2; ++pass) {
    for (int c = 0; c < count; ++c) {
      float dot = 0.0f;
      for (int i = 0; i < N; ++i) {
        dot += basis[c][i] * v[i];
      }
      for (int i = 0; i < N; ++i) {
        v[i] -= dot * basis[c][i];
      }
    }
  }
  float norm = 0.0f;
  for (int i = 0; i < N; ++i) {
    norm += v[i] * v[i];
  }
  return sqrt_strict(norm);
}

}  // namespace detail

// columns: E by column (columns[i] = what motor i produces per unit thrust, dim M).
template <int N, int M>
constexpr NullSpace<N> make_null_space(const float (&columns)[N][M]) {
  float basis[N][N] = {};  // row space first, then the null space
  int count = 0;
  for (int j = 0; j < M && count < N; ++j) {
    float v[N] = {};
    float scale = 0.0f;
    for (int i = 0; i < N; ++i) {
      v[i] = columns[i][j];
      scale += v[i] * v[i];
    }
    scale = sqrt_strict(scale);
    const float norm = detail::orthogonalize(v, basis, count);
    if (scale > 0.0f && norm > kNullSpaceTolerance * scale) {
      for (int i = 0; i < N; ++i) {
        basis[count][i] = v[i] / norm;
      }
      ++count;
    }
  }
  const int rank = count;
  for (int e = 0; e < N && count < N; ++e) {
    float v[N] = {};
    v[e] = 1.0f;
    const float norm = detail::orthogonalize(v, basis, count);
    if (norm > kNullSpaceTolerance) {
      for (int i = 0; i < N; ++i) {
        basis[count][i] = v[i] / norm;
      }
      ++count;
    }
  }
  NullSpace<N> space{};
  space.k = count - rank;
  for (int c = 0; c < space.k; ++c) {
    for (int i = 0; i < N; ++i) {
      space.z[c][i] = basis[rank + c][i];
    }
  }
  for (int i = 0; i < N; ++i) {
    float norm = 0.0f;
    for (int c = 0; c < space.k; ++c) norm += space.z[c][i] * space.z[c][i];
    space.row_norm[i] = sqrt_strict(norm);
    for (int j = 0; j < N; ++j) {
      float dot = 0.0f;
      for (int c = 0; c < space.k; ++c) dot += space.z[c][i] * space.z[c][j];
      space.projector[i][j] = dot;
    }
  }
  return space;
}

MIXER_FP_STRICT_END
}  // namespace mixer
