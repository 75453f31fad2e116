// Runs one generated table set (MIXER_TABLES, e.g. mixer_tables::octa_x::tables, from the
// header given with -include) through Mixer<N, M>::mix with the clip algorithm over a fixed
// pseudo-random command sequence (saturating, NaN, inf and 1e30 entries included) and prints
// one FNV-1a hash of every result byte and the state. Built twice by
// tests/test_cpp_fast_paths.py, with and without __SSE2__, the two hashes must be equal:
// the SIMD fast path (clip_cycle_sse2.hpp) equals the portable cycle bit for bit.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>

#include "mixer/mixer.hpp"
#include "result_hash.hpp"

namespace {

constexpr auto& kTables = MIXER_TABLES;
constexpr int kRotors = sizeof(kTables.output_min) / sizeof(float);
constexpr int kAxes = sizeof(kTables.scales) / sizeof(float);
constexpr int kCycles = 20000;

// A linear congruential generator: the same sequence on every build.
struct Sequence {
  std::uint32_t x = 12345u;
  float next(float lo, float hi) {
    x = x * 1664525u + 1013904223u;
    return lo + (hi - lo) * static_cast<float>(x >> 8) * (1.0f / 16777216.0f);
  }
};

}  // namespace

int main() {
  mixer::MixerConfig config;
  config.algorithm = mixer::Algorithm::Clip;
  const mixer::Mixer<kRotors, kAxes> mix(kTables, config);
  mixer::MixerState<kRotors> state;
  mixer::MixResult<kRotors, kAxes> out;
  Sequence random;
  std::uint64_t hash = result_hash::kStart;
  for (int cycle = 0; cycle < kCycles; ++cycle) {
    float command[kAxes];
    for (int k = 0; k < kAxes; ++k) {
      command[k] = random.next(-1.6f, 1.6f);
    }
    command[kAxes - 1] = random.next(-0.3f, 1.3f);  // thrust
    if (cycle % 97 == 0) command[cycle % kAxes] = std::numeric_limits<float>::quiet_NaN();
    if (cycle % 89 == 0) command[(cycle + 1) % kAxes] = std::numeric_limits<float>::infinity();
    if (cycle % 83 == 0) command[(cycle + 2) % kAxes] = -1e30f;
    state.stopped[1 % kRotors] = cycle >= 3 * kCycles / 4;  // the scalar cycle's stopped path
    mix.mix(state, command, 0.001f, out);
    hash = result_hash::add(hash, out);
    hash = result_hash::fnv1a(hash, state.previous, sizeof state.previous);
  }
  std::printf("%d %d %016llx\n", kRotors, kAxes, static_cast<unsigned long long>(hash));
  return 0;
}
