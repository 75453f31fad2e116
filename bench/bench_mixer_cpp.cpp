// Median time per mixing cycle of the header-only mixer, for PX4's quad_x and a flat
// octorotor (native normalization of docs/mixer.md section 1, computed here with Eigen),
// clip and px4 (airmodes 0, 1, 2). Commands vary every cycle (1024 pseudo-random ones, a
// share of them saturating); each result is forced to memory so no work can be removed.
// Build: g++ -std=c++17 -O2 -I cpp/include -I /usr/include/eigen3 (bench/bench_mixer.py).
// Output, one line per case: "<table> <algorithm> <airmode> <median ns> <saturated share>".
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "mixer/mixer.hpp"

namespace {

using mixer::Axis;
constexpr int kPool = 1024;   // distinct commands, cycled
constexpr int kCycles = 200000;  // per timed repetition
constexpr int kRepetitions = 21;

template <typename T>
inline void do_not_optimize(T& value) {
  asm volatile("" : : "r"(&value) : "memory");
}

constexpr float kR = 0.707107f;
constexpr mixer::MixerTables<4, 4> kQuadX{
    {Axis::Roll, Axis::Pitch, Axis::Yaw, Axis::Thrust},
    {{-kR, kR, 1.0f, 1.0f}, {kR, -kR, 1.0f, 1.0f}, {kR, kR, -1.0f, 1.0f}, {-kR, -kR, -1.0f, 1.0f}},
    {{-0.5f * kR, 0.5f * kR, 0.5f * kR, -0.5f * kR},
     {0.5f * kR, -0.5f * kR, 0.5f * kR, -0.5f * kR},
     {0.25f, 0.25f, -0.25f, -0.25f},
     {0.25f, 0.25f, 0.25f, 0.25f}},
    {0.0f, 0.0f, 0.0f, 0.0f},
    {1.0f, 1.0f, 1.0f, 1.0f},
    {1.0f, 1.0f, 1.0f, 1.0f}};

// Rotors at 22.5 + 45 i degrees, alternating spin: E_phys rows roll, pitch, yaw, thrust.
mixer::MixerTables<8, 4> make_octo() {
  Eigen::Matrix<double, 4, 8> e;
  for (int i = 0; i < 8; ++i) {
    const double chi = (22.5 + 45.0 * i) * 3.14159265358979 / 180.0;
    e.col(i) << std::sin(chi), -std::cos(chi), (i % 2 == 0 ? 0.05 : -0.05), 1.0;
  }
  const Eigen::Matrix<double, 8, 4> p = e.transpose() * (e * e.transpose()).inverse();
  const double rp = 0.5 / std::max(p.col(0).cwiseAbs().maxCoeff(), p.col(1).cwiseAbs().maxCoeff());
  const double s[4] = {rp, rp, 0.5 / p.col(2).cwiseAbs().maxCoeff(), 1.0 / p.col(3).maxCoeff()};
  mixer::MixerTables<8, 4> t{};
  const Axis axes[4] = {Axis::Roll, Axis::Pitch, Axis::Yaw, Axis::Thrust};
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 4; ++j) {
      t.mix[i][j] = static_cast<float>(p(i, j) * s[j]);
      t.effectiveness[j][i] = static_cast<float>(e(j, i) / s[j]);
    }
    t.output_max[i] = 1.0f;
  }
  for (int j = 0; j < 4; ++j) {
    t.axes[j] = axes[j];
    t.scales[j] = static_cast<float>(s[j]);
  }
  return t;
}

struct Pool {
  float command[kPool][4];
  Pool() {
    std::uint32_t s = 12345u;
    const auto uniform = [&s](float lo, float hi) {
      s ^= s << 13, s ^= s >> 17, s ^= s << 5;
      return lo + (hi - lo) * static_cast<float>(s >> 8) * (1.0f / 16777216.0f);
    };
    for (auto& c : command) {
      c[0] = uniform(-0.6f, 0.6f), c[1] = uniform(-0.6f, 0.6f), c[2] = uniform(-0.6f, 0.6f);
      c[3] = uniform(0.1f, 0.9f);
    }
  }
};

template <int N>
void bench(const char* name, const mixer::MixerTables<N, 4>& tables, const Pool& pool,
           mixer::Algorithm algorithm, mixer::Airmode airmode) {
  mixer::MixerConfig config;
  config.algorithm = algorithm;
  config.airmode = airmode;
  const mixer::Mixer<N, 4> mix(tables, config);
  mixer::MixerState<N> state;
  mixer::MixResult<N, 4> result{};
  int saturated = 0;
  for (const auto& c : pool.command) {
    mix.mix(state, c, 0.0f, result);
    std::int8_t* end = result.saturation + 4;
    saturated += std::any_of(+result.saturation, end, [](std::int8_t v) { return v != 0; });
  }
  double ns[kRepetitions];
  for (double& sample : ns) {
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < kCycles; ++k) {
      mix.mix(state, pool.command[k & (kPool - 1)], 0.0f, result);
      do_not_optimize(result);
    }
    const auto stop = std::chrono::steady_clock::now();
    sample = std::chrono::duration<double, std::nano>(stop - start).count() / kCycles;
  }
  std::nth_element(ns, ns + kRepetitions / 2, ns + kRepetitions);
  std::printf("%s %s %d %.2f %.3f\n", name, algorithm == mixer::Algorithm::Clip ? "clip" : "px4",
              static_cast<int>(airmode), ns[kRepetitions / 2], saturated / double(kPool));
}

template <int N>
void bench_all(const char* name, const mixer::MixerTables<N, 4>& tables, const Pool& pool) {
  using mixer::Airmode;
  bench(name, tables, pool, mixer::Algorithm::Clip, Airmode::Disabled);
  for (const Airmode a : {Airmode::Disabled, Airmode::RollPitch, Airmode::RollPitchYaw}) {
    bench(name, tables, pool, mixer::Algorithm::Px4, a);
  }
}

}  // namespace

int main() {
  static const Pool pool;
  const mixer::MixerTables<8, 4> octo = make_octo();
  bench_all("quad_x", kQuadX, pool);
  bench_all("octo", octo, pool);
  return 0;
}
