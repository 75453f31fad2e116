// A Mixer built at compile time (constexpr, mix.hpp) equals one built at run time, float for
// float, with the thrust model and idle on (their set-up takes square roots: sqrt_strict's
// compile-time branch, constexpr_sqrt.hpp); a Mixer linking one algorithm (linked.hpp) runs
// it. The prioritized one too: its tables (null space, crash basis, the closed form's slabs
// and their bounds) are compared byte for byte, and its mixes over saturating, non-finite
// and stopped-rotor commands. tests/test_cpp_constexpr_mixer.py builds this with g++ and
// clang++ against the tables header given with -include (MIXER_TABLES); -DMIXER_BAD_CONFIG
// asks for a constexpr clip-only Mixer with a px4 config, which must not compile (the
// MIXER_ENSURE fails).
#include <cstdio>
#include <cstring>
#include <limits>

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
constexpr mixer::Mixer<kRotors, kAxes, mixer::Algorithm::Prioritized> kPrioritized(
    kTables, config_of(mixer::Algorithm::Prioritized, 0.0f, 0.0f));
constexpr mixer::Mixer<kRotors, kAxes> kAllPrioritized(
    kTables, config_of(mixer::Algorithm::Prioritized, 0.3f, 0.05f));
static_assert(kClip.config().algorithm == mixer::Algorithm::Clip, "one algorithm: it runs");
static_assert(kPrioritized.prepared().prioritized_ready, "the prioritized tables are built");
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

// Mixes whose outputs differ over 600 commands: a third in range, the rest saturating, some
// NaN, -inf or 1e30 entries, thrust beyond both ends; rotor 1 stopped in the second half.
template <typename Fixed, typename Built>
int prioritized_differences(const Fixed& fixed, const Built& built) {
  mixer::MixerState<kRotors> a, b;
  int differ = 0;
  std::uint32_t x = 20261225u;
  auto next = [&x](float lo, float hi) {
    x = x * 1664525u + 1013904223u;
    return lo + (hi - lo) * static_cast<float>(x >> 8) * (1.0f / 16777216.0f);
  };
  for (int k = 0; k < 600; ++k) {
    const float spread = k % 3 == 0 ? 0.4f : 1.6f;
    float command[kAxes];
    for (float& c : command) c = next(-spread, spread);
    command[kAxes - 1] = next(-0.2f, 1.2f);
    if (k % 37 == 0) command[k % kAxes] = std::numeric_limits<float>::quiet_NaN();
    if (k % 41 == 0) command[(k + 1) % kAxes] = -std::numeric_limits<float>::infinity();
    if (k % 43 == 0) command[(k + 2) % kAxes] = 1e30f;
    a.stopped[1 % kRotors] = b.stopped[1 % kRotors] = k >= 300;
    mixer::MixResult<kRotors, kAxes> ra, rb;
    std::memset(&ra, 0, sizeof ra);
    std::memset(&rb, 0, sizeof rb);
    fixed.mix(a, command, 0.0025f, ra);
    built.mix(b, command, 0.0025f, rb);
    differ += std::memcmp(&ra, &rb, sizeof ra) != 0;
  }
  return differ;
}

template <typename T>
int differs(const T& a, const T& b) {  // member by member: padding bytes are not compared
  return std::memcmp(&a, &b, sizeof a) != 0;
}

// Members of the prepared prioritized tables that differ (prioritized_tables.hpp).
template <typename P>
int table_differences(const P& a, const P& b) {
  const auto &z = a.facets, &y = b.facets;
  const auto &s = a.start, &t = b.start;
  return differs(a.offset, b.offset) + differs(a.lp_column, b.lp_column) +
         differs(a.rows, b.rows) + differs(a.thrust, b.thrust) + differs(a.yaw, b.yaw) +
         differs(a.null_space.z, b.null_space.z) +
         differs(a.null_space.row_norm, b.null_space.row_norm) +
         differs(a.null_space.projector, b.null_space.projector) +
         differs(a.null_space.k, b.null_space.k) + differs(s.t, t.t) +
         differs(s.inverse, t.inverse) + differs(s.basis, t.basis) + differs(s.ok, t.ok) +
         differs(z.n, y.n) + differs(z.lower, y.lower) + differs(z.upper, y.upper) +
         differs(z.yaw_pos, y.yaw_pos) + differs(z.yaw_neg, y.yaw_neg) +
         differs(z.thrust_pos, y.thrust_pos) + differs(z.thrust_neg, y.thrust_neg) +
         differs(z.term, y.term) + differs(z.pos, y.pos) + differs(z.neg, y.neg) +
         differs(z.unclear, y.unclear) + differs(z.lo, y.lo) + differs(z.hi, y.hi) +
         differs(z.t0_lo, y.t0_lo) + differs(z.t0_hi, y.t0_hi) +
         differs(z.stopped_lower, y.stopped_lower) + differs(z.stopped_upper, y.stopped_upper) +
         differs(z.t0_stopped, y.t0_stopped) + differs(z.g, y.g) + differs(z.mix, y.mix) +
         differs(z.begin, y.begin) + differs(z.column, y.column) + differs(z.ready, y.ready) +
         differs(z.mix_exact, y.mix_exact) + differs(a.right_inverse, b.right_inverse);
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
  // Built at run time (volatile: the compiler may not fold their set-up into constants).
  volatile float no_factor = 0.0f;
  const mixer::Mixer<kRotors, kAxes, mixer::Algorithm::Prioritized> prioritized(
      kTables, config_of(mixer::Algorithm::Prioritized, no_factor, no_factor));
  const mixer::Mixer<kRotors, kAxes> all_prioritized(
      kTables, config_of(mixer::Algorithm::Prioritized, 0.3f + no_factor, 0.05f));
  std::printf("%d %d %d %d\n", prioritized_differences(kPrioritized, prioritized),
              prioritized_differences(kAllPrioritized, all_prioritized),
              table_differences(kPrioritized.prepared().prioritized,
                                prioritized.prepared().prioritized),
              table_differences(kAllPrioritized.prepared().prioritized,
                                all_prioritized.prepared().prioritized));
  // What the set-up built, so that the test knows which parts it compared.
  const auto& p = kPrioritized.prepared().prioritized;
  std::printf("ready %d k %d start %d\n", p.facets.ready ? 1 : 0, p.null_space.k,
              p.start.ok ? 1 : 0);
  return 0;
}
