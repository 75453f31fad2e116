// Instructions per mix, for bench/bench_instructions.py (which counts them with valgrind's
// callgrind, free of the machine's load): mixes the bench's 1,024 varied commands (the pool
// of bench_mixer_cpp.cpp) `reps` times with one airframe's generated tables and one
// algorithm. Usage: bench_instructions REPS AIRFRAME ALGORITHM (0 clip, 1 px4 airmode 1,
// 3 prioritized).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "mixer/mixer.hpp"
#include MIXER_BENCH_AIRFRAMES_HEADER

namespace {

std::uint32_t seed = 12345u;
float uniform(float lo, float hi) {
  seed ^= seed << 13, seed ^= seed >> 17, seed ^= seed << 5;
  return lo + (hi - lo) * static_cast<float>(seed >> 8) * (1.0f / 16777216.0f);
}

template <typename T>
void do_not_optimize(T& value) {
  asm volatile("" : : "g"(&value) : "memory");
}

// The bench's draws: roll, pitch, yaw (and fx, fy) in [-0.6, 0.6], thrust in [0.1, 0.9].
template <int N, int M>
void run(const mixer::MixerTables<N, M>& tables, mixer::Algorithm algorithm, int reps) {
  static float commands[1024][M];
  for (auto& c : commands) {
    const float r = uniform(-0.6f, 0.6f), p = uniform(-0.6f, 0.6f), y = uniform(-0.6f, 0.6f);
    const float t = uniform(0.1f, 0.9f), fx = uniform(-0.6f, 0.6f), fy = uniform(-0.6f, 0.6f);
    const float four[4] = {r, p, y, t}, six[6] = {r, p, y, fx, fy, t};
    std::memcpy(c, M == 4 ? four : six, sizeof c);
  }
  mixer::MixerConfig config;
  config.algorithm = algorithm;
  config.airmode = mixer::Airmode::RollPitch;
  const auto owned = std::make_unique<const mixer::Mixer<N, M>>(tables, config);
  mixer::MixerState<N> state;
  mixer::MixResult<N, M> result{};
  for (int rep = 0; rep < reps; ++rep) {
    for (const auto& c : commands) {
      owned->mix(state, c, 0.0f, result);
      do_not_optimize(result);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) return 2;
  const int reps = std::atoi(argv[1]);
  const auto algorithm = static_cast<mixer::Algorithm>(std::atoi(argv[3]));
#define MIXER_BENCH_ONE(name) \
  if (std::strcmp(argv[2], #name) == 0) run(mixer_tables::name::tables, algorithm, reps);
  MIXER_BENCH_AIRFRAMES(MIXER_BENCH_ONE)
  return 0;
}
