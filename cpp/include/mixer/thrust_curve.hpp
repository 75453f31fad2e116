// Thrust model of a motor (docs/mixer.md section 4.1; PX4's THR_MDL_FAC = f in [0, 1]):
// command y produces relative thrust t = f y^2 + (1 - f) y, odd-symmetric for reversible
// motors (t(-y) = -t(y)). The inverse is written in the rationalized form
// y = 2 t / ((1 - f) + sqrt((1 - f)^2 + 4 f |t|)), algebraically the spec's
// (-(1 - f) + sqrt(...)) / (2 f) but free of cancellation for small f and exact (y = t)
// at f = 0, so that thrust_from_command(command_from_thrust(t)) == t to a few ulps.
#pragma once

#include "mixer/fp_strict.hpp"

#include <cmath>

MIXER_FP_STRICT_BEGIN
namespace mixer {

// y: motor command in [-1, 1]; f: thrust model factor in [0, 1]. Returns t in [-1, 1].
constexpr float thrust_from_command(float y, float f) {
  return y * (f * std::fabs(y) + (1.0f - f));
}

// t: normalized thrust in [-1, 1]; f in [0, 1]. Returns the command y in [-1, 1].
constexpr float command_from_thrust(float t, float f) {
  const float linear = 1.0f - f;
  const float denominator = linear + sqrt_strict(linear * linear + 4.0f * f * std::fabs(t));
  // The denominator is 0 only for f = 1 and t = 0, where y = 0. In float32 the quotient
  // can round to 1 + 1 ulp at |t| = 1 (f = 0.382 does): commands are clamped to [-1, 1].
  const float y = denominator > 0.0f ? 2.0f * t / denominator : 0.0f;
  return y > 1.0f ? 1.0f : (y < -1.0f ? -1.0f : y);
}

MIXER_FP_STRICT_END
}  // namespace mixer
