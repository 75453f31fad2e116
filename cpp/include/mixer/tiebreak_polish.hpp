// The last step of the LP's tie-break (prioritized.hpp, after least_distance.hpp): its
// output re-solved from the original data once its active set is known. Goldfarb-Idnani
// moves in the float32 null space Z of E and accepts rows violated by rounding, which on
// 13 to 16 rotors (k = 9 to 12, a dozen active rows) leaves the output 1e-5 off the fiber's
// nearest point and E u off a* by 3e-6. Here the motors on a bound stay there and the free
// ones F solve the tie-break's KKT system min |u_F - c_F|^2 over E_F u_F = a* - E_B u_B
// directly, with the right side exact to float32 (simplex_refactor.hpp's products): by
// E_F E_F^T (rows) when |F| >= rows, else as least squares by E_F^T E_F. A solve that
// would leave the bounds or move farther than rounding (a wrong active set) is not taken.
#pragma once

#include "mixer/fp_strict.hpp"
#include "mixer/prioritized_tables.hpp"
#include "mixer/simplex_refactor.hpp"
#include "mixer/small_solve.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

inline constexpr float kAtBound = 1e-5f;      // |u - bound| below this: on the bound
inline constexpr float kPolishReach = 1e-3f;  // a polish moving a motor farther: not taken
inline constexpr int kPolishPasses = 3;       // solves, each holding the motors it pushed out

// u: the tie-break's output (in), polished (out); u0: the levels' point (E u0 = a*);
// target: c = P a*; columns: E by column; p: the LP rows. Dims N.
namespace detail {

// One solve of the KKT system with the motors in `free` (nf of them) free and the others
// at v; the free ones' values into w. False when the system is singular.
template <int N, int M>
bool polish_solve(const float (&columns)[N][M], const PrioritizedTables<N, M>& p,
                  const float (&u0)[N], const float (&v)[N], const int (&free)[N], int nf,
                  float (&w)[N]) {
  constexpr int S = N > M ? N : M;
  const int rows = p.rows < M ? p.rows : M;
  float g[M];  // a* - E v: the rows' residual at the held motors and c_F
  for (int r = 0; r < rows; ++r) {
    const int j = p.lp_column[r];
    ExactSum s;
    for (int i = 0; i < N; ++i) s.add(columns[i][j], u0[i]), s.add(-columns[i][j], v[i]);
    g[r] = s.value();
  }
  const bool by_rows = nf >= rows;
  const int n = by_rows ? rows : nf;
  float m[S][S] = {};
  float b[S] = {};
  float x[S] = {};
  for (int a = 0; a < n; ++a) {
    for (int c = 0; c < n; ++c) {
      float sum = 0.0f;  // (E_F E_F^T)_ac or (E_F^T E_F)_ac
      for (int f = 0; f < nf && by_rows; ++f) {
        sum += columns[free[f]][p.lp_column[a]] * columns[free[f]][p.lp_column[c]];
      }
      for (int r = 0; r < rows && !by_rows; ++r) {
        sum += columns[free[a]][p.lp_column[r]] * columns[free[c]][p.lp_column[r]];
      }
      m[a][c] = sum;
    }
    float sum = 0.0f;
    for (int r = 0; r < rows && !by_rows; ++r) sum += columns[free[a]][p.lp_column[r]] * g[r];
    b[a] = by_rows ? g[a] : sum;
  }
  if (!solve_small(m, b, n, x)) return false;
  for (int f = 0; f < nf; ++f) {
    float d = by_rows ? 0.0f : x[f];
    for (int r = 0; r < rows && by_rows; ++r) d += columns[free[f]][p.lp_column[r]] * x[r];
    w[f] = v[free[f]] + d;
  }
  return true;
}

}  // namespace detail

// u: the tie-break's output (in), polished (out); u0: the levels' point (E u0 = a*);
// target: c = P a*; columns: E by column; p: the LP rows. Dims N. A free motor the solve
// takes past a bound is held there and the solve repeated (at most kPolishPasses).
template <int N, int M>
void polish_tiebreak(const float (&columns)[N][M], const PrioritizedTables<N, M>& p,
                     const float (&u0)[N], const float (&target)[N], const float (&lo)[N],
                     const float (&hi)[N], float (&u)[N]) {
  float v[N];
  for (int i = 0; i < N; ++i) {
    const bool at_lo = !(u[i] > lo[i] + kAtBound), at_hi = !(u[i] < hi[i] - kAtBound);
    v[i] = at_lo ? lo[i] : (at_hi ? hi[i] : target[i]);
  }
  for (int pass = 0; pass < kPolishPasses; ++pass) {
    int free[N];
    int nf = 0;
    for (int i = 0; i < N; ++i) {
      if (v[i] != lo[i] && v[i] != hi[i]) free[nf++] = i;
    }
    float w[N];
    if (nf == 0 || !detail::polish_solve(columns, p, u0, v, free, nf, w)) return;
    bool inside = true;
    for (int f = 0; f < nf; ++f) {
      const int i = free[f];
      const float move = w[f] - u[i];
      if (!(move < kPolishReach && move > -kPolishReach)) return;  // not a polish
      const bool below = w[f] < lo[i], above = w[f] > hi[i];
      inside &= !below && !above;
      v[i] = below ? lo[i] : (above ? hi[i] : v[i]);
    }
    if (!inside) continue;
    for (int f = 0; f < nf; ++f) v[free[f]] = w[f];
    for (int i = 0; i < N; ++i) u[i] = v[i];
    return;
  }
}

MIXER_FP_STRICT_END
}  // namespace mixer
