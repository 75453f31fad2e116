// What every mixing cycle returns (docs/mixer.md section 5).
#pragma once

#include <cstddef>
#include <cstdint>

#include "mixer/fp_strict.hpp"
#include "mixer/tables.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

template <int N, int M>
struct MixResult {
  static_assert(N >= 1 && N <= kMaxRotors, "rotor count must be in [1, 16]");
  static_assert(M >= 1 && M <= kMaxAxes, "axis count must be in [1, 6]");

  float outputs[N];             // motor commands y, [0, 1] ([-1, 1] reversible)
  float thrust[N];              // normalized thrust t = f y^2 + (1 - f) y (odd for reversible)
  float achieved[M];            // effectiveness @ thrust, command units
  float unallocated[M];         // demand - achieved, command units
  std::int8_t saturation[M];    // +1 / -1: not delivered upwards / downwards; 0 delivered
  std::int8_t motor_limit[N];   // kMotorLimit{Lower, None, Upper, Stopped}
  std::uint32_t flags;          // kFlag* bits (types.hpp)
};

// Alignment of a cycle's local float arrays: 16 with SSE2 (whole-vector loads); a float's
// without SIMD, where a frame realigned to 16 costs up to 12 bytes of stack and two
// instructions.
inline constexpr std::size_t kLocalAlign =
#if defined(__SSE2__)
    16;
#else
    alignof(float);
#endif

// An array of dim K that a cycle needs until section 5 (mix.hpp, cycle.hpp). kInResult: the
// result's field `field` of that dim, which only section 5 writes, each entry read before
// its own is written (finish_scalar, finish_m4, finish_rolled, allocation_feedback): no
// frame holds it (on a Cortex-M, the frame that px4's call stacks on). Else its own array.
template <int K, bool kInResult>
struct CycleArray {
  explicit CycleArray(float (&)[K]) {}
  alignas(kLocalAlign) float values[K];
};
template <int K>
struct CycleArray<K, true> {
  explicit CycleArray(float (&field)[K]) : values(field) {}
  float (&values)[K];
};

// Where a CycleArray is in the result: without SIMD (with SSE2 the vectorized loops want
// arrays nothing aliases). The sanitized command and the demand (in achieved, unallocated):
// up to four axes (with six GCC keeps the demand in callee-saved registers across px4's
// call while it is a local: nfx6, some 17 instructions fewer per mix).
inline constexpr bool kNoSimd =
#if defined(__SSE2__)
    false;
#else
    true;
#endif
template <int M>
inline constexpr bool kKeepInResult = kNoSimd && M <= 4;

MIXER_FP_STRICT_END
}  // namespace mixer
