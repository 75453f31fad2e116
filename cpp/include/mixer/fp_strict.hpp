// Floating point as the host computes it, whatever the firmware's flags: every mixer header
// wraps its code in MIXER_FP_STRICT_BEGIN / MIXER_FP_STRICT_END, which turn off the
// contraction of a * b + c into one fused multiply-add (GCC contracts by default in its GNU
// modes, and a Cortex-M4F has FMA: outputs then differed from the host's in the last bits).
// The user's own code keeps its flags: the region is pushed and popped. mixer::sqrt_strict
// is the correctly rounded square root without errno: std::sqrt keeps a call to newlib's
// errno-setting sqrtf for negative arguments, which drags errno into a firmware image.
#pragma once

#include "mixer/constexpr_sqrt.hpp"

// Only where the target has a fused multiply-add (a Cortex-M4F, x86 with -mfma): GCC does
// not inline across different optimize settings, so elsewhere the region would only cost.
#if defined(__ARM_FEATURE_FMA) || defined(__FMA__)
#define MIXER_FP_STRICT 1
#endif

#if defined(MIXER_FP_STRICT) && defined(__clang__)
#define MIXER_FP_STRICT_BEGIN _Pragma("float_control(push)") _Pragma("clang fp contract(off)")
#define MIXER_FP_STRICT_END _Pragma("float_control(pop)")
#elif defined(MIXER_FP_STRICT) && defined(__GNUC__)
#define MIXER_FP_STRICT_BEGIN \
  _Pragma("GCC push_options") _Pragma("GCC optimize(\"fp-contract=off\")")
#define MIXER_FP_STRICT_END _Pragma("GCC pop_options")
#else
#define MIXER_FP_STRICT_BEGIN
#define MIXER_FP_STRICT_END
#endif

namespace mixer {

MIXER_FP_STRICT_BEGIN
namespace detail {
// The run-time square root: one instruction on an FPU that has it (vsqrt.f32 on a
// Cortex-M4F, no errno call), the built-in elsewhere. (An asm statement may not appear in
// a C++17 constexpr function: hence a function of its own.)
inline float sqrt_run_time(float x) {
#if defined(__GNUC__) && defined(__ARM_FP) && (__ARM_FP & 4)
  float root;
  __asm("vsqrt.f32 %0, %1" : "=t"(root) : "t"(x));
  return root;
#else
  return __builtin_sqrtf(x);
#endif
}
}  // namespace detail

// sqrt(x), correctly rounded (IEEE 754), NaN for x < 0, at run time and in a constant
// expression (constexpr_sqrt.hpp, exact too), so a Mixer built at compile time holds the
// same floats as one built at start-up.
constexpr float sqrt_strict(float x) {
#if defined(__GNUC__) || defined(__clang__)
  if (__builtin_is_constant_evaluated()) {
    return detail::sqrt_constexpr(x);
  }
#endif
  return detail::sqrt_run_time(x);
}
MIXER_FP_STRICT_END

}  // namespace mixer
