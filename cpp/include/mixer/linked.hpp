// Which algorithms a Mixer links (mix.hpp). Mixer<N, M> links all four and picks one per
// cycle from config.algorithm (the host, the bindings, tools); Mixer<N, M, Algorithm::Clip>
// (or any list of algorithms) compiles only the listed ones, so a firmware image holds the
// code of the algorithm it flies and nothing else (docs/firmware.md). A config naming an
// algorithm the Mixer does not link is a failed precondition (MIXER_ENSURE): the first
// listed algorithm is used instead.
#pragma once

#include "mixer/config.hpp"
#include "mixer/fp_strict.hpp"
#include "mixer/types.hpp"

MIXER_FP_STRICT_BEGIN
namespace mixer {

template <Algorithm... kLinked>
struct Linked {
  static constexpr bool kAll = sizeof...(kLinked) == 0;

  static constexpr bool has(Algorithm a) { return kAll || ((a == kLinked) || ...); }

  // Only `a` is linked: the cycle needs no test of config.algorithm.
  static constexpr bool only(Algorithm a) { return sizeof...(kLinked) == 1 && has(a); }

  // What a config with an unlinked algorithm gets: the first listed one.
  static constexpr Algorithm fallback() {
    const Algorithm listed[] = {kLinked..., Algorithm::Px4};
    return listed[0];
  }

  // The default config of a Mixer that links these: MixerConfig{}, with the first listed
  // algorithm (Mixer<N, M, Algorithm::Clip>(tables) is a clip mixer).
  static constexpr MixerConfig default_config() {
    MixerConfig config{};
    config.algorithm = kAll ? config.algorithm : fallback();
    return config;
  }

  // px4 and px4-ca share the desaturation code (px4_desaturate.hpp).
  static constexpr bool kPx4 = has(Algorithm::Px4) || has(Algorithm::Px4Ca);
  static constexpr bool kPrioritized = has(Algorithm::Prioritized);
};

MIXER_FP_STRICT_END
}  // namespace mixer
