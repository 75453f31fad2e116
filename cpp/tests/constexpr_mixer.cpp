// A Mixer built at compile time (constexpr, mix.hpp) equals one built at run time, float for
// float, with the thrust model and idle on (their set-up takes square roots: sqrt_strict's
// compile-time branch, constexpr_sqrt.hpp); a Mixer linking one algorithm (linked.hpp) runs
// it. tests/test_cpp_constexpr_mixer.py builds this with g++ and clang++ against the
// tables header given with -include (MIXER_TABLES); -DMIXER_BAD_CONFIG asks for a constexpr
// clip-only Mixer with a px4 config, which must not compile (the MIXER_ENSURE fails).
#include <cstdio>
#include <cstring>

#include "mixer/mixer.hpp"

namespace {

constexpr auto& kTables = MIXER_TABLES;
constexpr int kRotors = sizeof(kTables.output_min) / sizeof(float);
constexpr int kAxes = sizeof(kTables.scales) / sizeof(float);

constexpr mixer::MixerConfig config_of(mixer::Algorithm algorithm, float f, float idle) {
  mixer::MixerConfig config{};
  config.algorithm = algorithm;
  config.airmode = mixer::Airmode::RollPitch;
  config.thrust_model_factor = f;
  config.idle = idle;
  return config;
}

constexpr mixer::Mixer<kRotors, kAxes> kAll(kTables,
                                             config_of(mixer::Algorithm::Px4, 0.3f, 0.05f));
constexpr mixer::Mixer<kRotors, kAxes, mixer::Algorithm::Clip> kClip(kTables);
constexpr mixer::Mixer<kRotors, kAxes, mixer::Algorithm::Px4Ca> kPx4Ca(
    kTables, config_of(mixer::Algorithm::Px4Ca, 0.5f, 0.1f));
static_assert(kClip.config().algorithm == mixer::Algorithm::Clip, "one algorithm: it runs");
static_assert(kAll.config().thrust_model_factor == 0.3f, "the config is stored");
#if defined(MIXER_BAD_CONFIG)
constexpr mixer::Mixer<kRotors, kAxes, mixer::Algorithm::Clip> kBad(
    kTables, config_of(mixer::Algorithm::Px4, 0.0f, 0.0f));
#endif

template <typename Fixed, typename Built>
int differences(const Fixed& fixed, const Built& built) {
  mixer::MixerState<kRotors> a, b;
  int differ = 0;
  std::uint32_t x = 99u;
  for (int k = 0; k < 2000; ++k) {
    float command[kAxes];
    for (float& c : command) {
      x = x * 1664525u + 1013904223u;
      c = -1.5f + 3.0f * static_cast<float>(x >> 8) * (1.0f / 16777216.0f);
    }
    a.stopped[0] = b.stopped[0] = k % 7 == 0;
    mixer::MixResult<kRotors, kAxes> ra, rb;
    std::memset(&ra, 0, sizeof ra);  // padding bytes too: the results are compared whole
    std::memset(&rb, 0, sizeof rb);
    fixed.mix(a, command, 0.0025f, ra);
    built.mix(b, command, 0.0025f, rb);
    differ += std::memcmp(&ra, &rb, sizeof ra) != 0;
  }
  return differ;
}

}  // namespace

int main() {
  const mixer::Mixer<kRotors, kAxes> all(kTables, config_of(mixer::Algorithm::Px4, 0.3f, 0.05f));
  mixer::MixerConfig clip{};
  clip.algorithm = mixer::Algorithm::Clip;
  const mixer::Mixer<kRotors, kAxes> clip_built(kTables, clip);
  const mixer::Mixer<kRotors, kAxes> px4ca(kTables,
                                           config_of(mixer::Algorithm::Px4Ca, 0.5f, 0.1f));
  std::printf("%d %d %d\n", differences(kAll, all), differences(kClip, clip_built),
              differences(kPx4Ca, px4ca));
  return 0;
}
