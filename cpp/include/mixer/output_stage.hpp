// Output stage (docs/mixer.md section 4): motor limits with idle as a thrust-space lower
// limit, thrust model inversion, slew limiting, stopped motors. Thrust model: thrust_curve.hpp
// (applied coefficient by coefficient with std::sqrt: Eigen's packet sqrt is approximate).
#pragma once

#include <cstdint>

#include "mixer/clip.hpp"
#include "mixer/state.hpp"
#include "mixer/thrust_curve.hpp"
#include "mixer/types.hpp"
#include "mixer/vectors.hpp"

namespace mixer {

// A motor is "at a limit" (motor_limit +-1) within this distance, in normalized thrust
// (section 5): the desaturation arithmetic can leave an output an ulp inside its limit.
inline constexpr float kMotorLimitTolerance = 1e-6f;

// Limits of running motors, dim N, in thrust (lo, hi) and in commands (y_lo, y_hi).
template <int N>
struct MotorLimits {
  MotorVector<N> lo;    // max(output_min, t_idle); a reversible rotor (output_min < 0): no idle
  MotorVector<N> hi;    // output_max
  MotorVector<N> y_lo;  // command at lo (exactly y_idle where idle is the limit)
  MotorVector<N> y_hi;  // command at hi
  MotorVector<N> at_lo;  // lo + kMotorLimitTolerance: thrust at or below it, motor_limit -1
  MotorVector<N> at_hi;  // hi - kMotorLimitTolerance: thrust at or above it, motor_limit +1
};

// output_min, output_max: dim N, normalized thrust; idle: y_idle; f: thrust model factor.
template <int N>
MotorLimits<N> make_motor_limits(const float (&output_min)[N], const float (&output_max)[N],
                                 float idle, float f) {
  static_assert(N >= 1 && N <= kMaxRotors, "rotor count must be in [1, 16]");
  const float t_idle = thrust_from_command(idle, f);  // section 4.2
  MotorLimits<N> limits;
  for (int i = 0; i < N; ++i) {
    const bool idle_applies = output_min[i] >= 0.0f && t_idle > output_min[i];
    const float hi = output_max[i];
    const float lo = idle_applies ? t_idle : output_min[i];
    const float y_hi = command_from_thrust(hi, f);
    const float y_lo = idle_applies ? idle : command_from_thrust(lo, f);
    limits.hi(i) = hi;
    limits.lo(i) = lo < hi ? lo : hi;
    limits.y_hi(i) = y_hi;
    limits.y_lo(i) = y_lo < y_hi ? y_lo : y_hi;
    limits.at_lo(i) = limits.lo(i) + kMotorLimitTolerance;
    limits.at_hi(i) = hi - kMotorLimitTolerance;
  }
  return limits;
}

// Largest command change per cycle, command units; 0 = no limit (section 4.3).
inline float slew_step(float slew_rate, float dt) {
  return slew_rate > 0.0f && dt > 0.0f ? slew_rate * dt : 0.0f;
}

// Commands y for thrust x (x inside [lo, hi]), kept inside [y_lo, y_hi] against rounding.
template <int N>
MIXER_INLINE MotorVector<N> commands_from_thrust(const MotorVector<N>& x,
                                                 const MotorLimits<N>& limits, float f) {
  if (f > 0.0f) {
    const auto inverse = [f](float t) { return command_from_thrust(t, f); };
    return clamp_to_limits(MotorVector<N>(x.unaryExpr(inverse)), limits.y_lo, limits.y_hi);
  }
  return x;  // f = 0: the identity, and y_lo, y_hi equal lo, hi exactly
}

// Thrust t(y) of commands y, dim N.
template <int N>
MIXER_INLINE MotorVector<N> thrust_from_commands(const MotorVector<N>& y, float f) {
  if (f > 0.0f) {
    return y.unaryExpr([f](float command) { return thrust_from_command(command, f); });
  }
  return y;
}

// target moved at most `step` (> 0, command units) from `previous`, dim N. The test is on
// the move itself, so a move of exactly `step` lands on the target (clamping to
// previous +- step instead would round it an ulp off and report a limit that did not act).
template <int N>
MotorVector<N> slew_limit(float step, const MotorVector<N>& previous,
                          const MotorVector<N>& target) {
  MotorVector<N> y;
  for (int i = 0; i < N; ++i) {
    const float move = target(i) - previous(i);
    y(i) = move > step ? previous(i) + step : (move < -step ? previous(i) - step : target(i));
  }
  return y;
}

// Commands of stopped motors set to exactly +0 (section 4.4), dim N.
template <int N>
MotorVector<N> stopped_to_zero(MotorVector<N> y, const bool (&stopped)[N]) {
  for (int i = 0; i < N; ++i) {
    y(i) = stopped[i] ? 0.0f : y(i);
  }
  return y;
}

// motor_limit codes of running motors from the thrust t their final commands make: +1 at
// hi, -1 at lo (+1 when they coincide), 0 between (dim N). Integer arithmetic on the two
// comparisons: no branch. Stopped motors (+2) are marked by the caller.
template <int N>
MIXER_INLINE void motor_limit_codes(const MotorVector<N>& t, const MotorLimits<N>& limits,
                                    std::int8_t (&motor_limit)[N]) {
  for (int i = 0; i < N; ++i) {
    const int upper = t.coeff(i) >= limits.at_hi.coeff(i) ? 1 : 0;
    const int lower = t.coeff(i) <= limits.at_lo.coeff(i) ? 1 : 0;
    motor_limit[i] = static_cast<std::int8_t>(upper - lower + (upper & lower));
  }
}

}  // namespace mixer
