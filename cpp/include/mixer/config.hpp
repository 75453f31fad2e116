// Run-time settings of a mixer (docs/mixer.md sections 3 and 4) and their validation.
// Invalid fields are clamped to a safe value through MIXER_ENSURE (ensure.hpp).
#pragma once

#include <cstdint>
#include <cstring>

#include "mixer/ensure.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/types.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

struct MixerConfig {
  Algorithm algorithm = Algorithm::Px4;
  Airmode airmode = Airmode::Disabled;
  float yaw_headroom = 0.15f;        // px4 mix_yaw: upper limit output_max + this, in [0, 1]
  float thrust_model_factor = 0.0f;  // f of t = f y^2 + (1 - f) y, in [0, 1] (THR_MDL_FAC)
  float idle = 0.0f;                 // y_idle, motor command of a running motor, in [0, 1)
  float slew_rate = 0.0f;            // motor command units per second, >= 0; 0 = off
  // prioritized (docs/prioritized.md section 2):
  float budget = 1.0f;               // thrust may rise to d_t + budget (1 - d_t), in [0, 1]
  float yaw_reserve = 0.0f;          // R, yaw command units, in [0, 1]; 0 = off
  Group order[4] = {Group::Attitude, Group::Thrust, Group::Yaw, Group::Force};  // a permutation
};

// True for a finite float, by its bit pattern: immune to -ffinite-math-only. constexpr
// (a Mixer can be built at compile time, mix.hpp): GCC and Clang's __builtin_bit_cast.
constexpr bool is_finite(float value) {
#if defined(__GNUC__) || defined(__clang__)
  const auto bits = __builtin_bit_cast(std::uint32_t, value);
#else
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
#endif
  return (bits & 0x7f800000u) != 0x7f800000u;
}

namespace detail {

// Clamps `value` into [lo, hi]; a non-finite value becomes `fallback`. False if it changed.
constexpr bool ensure_range(float& value, float lo, float hi, float fallback, const char* message) {
  const bool finite = is_finite(value);
  const bool valid = finite && value >= lo && value <= hi;
  if (MIXER_ENSURE(valid, message)) {
    return true;
  }
  value = !finite ? fallback : (value < lo ? lo : hi);
  return false;
}

}  // namespace detail

// Makes every field of `config` valid, clamping offenders; false if anything was changed.
constexpr bool validate_config(MixerConfig& config) {
  bool valid = true;
  const auto algorithm = static_cast<std::uint8_t>(config.algorithm);
  if (!MIXER_ENSURE(algorithm <= 3u, "algorithm must be Clip, Px4, Px4Ca or Prioritized")) {
    config.algorithm = Algorithm::Px4;
    valid = false;
  }
  const auto airmode = static_cast<std::uint8_t>(config.airmode);
  if (!MIXER_ENSURE(airmode <= 2u, "airmode must be 0, 1 or 2")) {
    config.airmode = Airmode::Disabled;
    valid = false;
  }
  // The largest float below 1: idle must stay below full command.
  constexpr float kBelowOne = 0.99999994f;
  valid &= detail::ensure_range(config.yaw_headroom, 0.0f, 1.0f, 0.15f,
                                "yaw_headroom must be in [0, 1]");
  valid &= detail::ensure_range(config.thrust_model_factor, 0.0f, 1.0f, 0.0f,
                                "thrust_model_factor must be in [0, 1]");
  valid &= detail::ensure_range(config.idle, 0.0f, kBelowOne, 0.0f, "idle must be in [0, 1)");
  valid &= detail::ensure_range(config.slew_rate, 0.0f, 3.4e38f, 0.0f,
                                "slew_rate must be finite and >= 0 (1/s)");
  valid &= detail::ensure_range(config.budget, 0.0f, 1.0f, 1.0f, "budget must be in [0, 1]");
  valid &= detail::ensure_range(config.yaw_reserve, 0.0f, 1.0f, 0.0f,
                                "yaw_reserve must be in [0, 1]");
  unsigned seen = 0u;
  for (const Group g : config.order) {
    const auto bit = static_cast<std::uint8_t>(g);
    seen |= bit < 4u ? 1u << bit : 16u;
  }
  if (!MIXER_ENSURE(seen == 15u, "order must be a permutation of the four groups")) {
    const MixerConfig defaults{};
    for (int k = 0; k < 4; ++k) {
      config.order[k] = defaults.order[k];
    }
    valid = false;
  }
  return valid;
}

MIXER_FP_STRICT_END
}  // namespace mixer
