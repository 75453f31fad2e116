// The test vectors of the firmware check (tests/test_firmware.py), built twice from this one
// file: for the Cortex-M4F (run under QEMU, semihosting output) and for the host. For every
// algorithm it mixes a fixed sequence of commands (in range, saturating, NaN, inf, 1e30, a
// stopped rotor, a NaN or negative dt) through a generated table (MIXER_TABLES, from the header given with
// -include) and prints one line "<algorithm> <hash>" with an FNV-1a hash of every result
// field; host and target lines must be equal. On the target it also prints, per algorithm,
// "<algorithm> instructions <mean> <worst>": instructions per mix under `qemu -icount
// shift=0` (1 ns per instruction), from the SysTick counter over kRepeats back-to-back mixes
// of one vector, less an empty loop's cost; and "<algorithm> stack <bytes> <vector>": the
// deepest stack of one mix call over the vectors and the first vector that reached it
// (painted words, stack_of_mix). MIXER_NO_MIX builds the harness alone (a size baseline).
#include <cstdint>
#include <cstring>
#include <limits>

#include "mixer/mixer.hpp"
#include "result_hash.hpp"

#if defined(MIXER_TARGET)
#include "semihosting.hpp"
#else
#include <cstdio>
#endif

namespace {

constexpr auto& kTables = MIXER_TABLES;
constexpr int kRotors = sizeof(kTables.output_min) / sizeof(float);
constexpr int kAxes = sizeof(kTables.scales) / sizeof(float);
constexpr int kVectors = 400;

void print(const char* text) {
#if defined(MIXER_TARGET)
  semihosting::write(text);
#else
  std::fputs(text, stdout);
#endif
}

// "<name> <16 hex digits>" or "<name> cycles <a> <b>", without printf (none on the target).
void print_line(const char* name, const char* middle, std::uint64_t a, std::uint64_t b,
                bool hex) {
  char line[96];
  int n = 0;
  for (const char* c = name; *c != '\0';) line[n++] = *c++;
  for (const char* c = middle; *c != '\0';) line[n++] = *c++;
  auto put = [&](std::uint64_t value) {
    char digits[24];
    int k = 0;
    const unsigned base = hex ? 16u : 10u;
    do {
      digits[k++] = "0123456789abcdef"[value % base];
      value /= base;
    } while (value != 0u || (hex && k < 16));
    while (k > 0) line[n++] = digits[--k];
  };
  put(a);
  if (!hex) {
    line[n++] = ' ';
    put(b);
  }
  line[n++] = '\n';
  line[n] = '\0';
  print(line);
}

struct Sequence {  // a linear congruential generator: the same numbers on every build
  std::uint32_t x = 20261216u;
  float next(float lo, float hi) {
    x = x * 1664525u + 1013904223u;
    return lo + (hi - lo) * static_cast<float>(x >> 8) * (1.0f / 16777216.0f);
  }
};

void command_of(int k, float (&command)[kAxes]) {
  Sequence random;
  random.x += static_cast<std::uint32_t>(k) * 7919u;
  const float spread = k % 3 == 0 ? 0.4f : 1.6f;  // a third in range, the rest saturating
  for (int a = 0; a < kAxes; ++a) command[a] = random.next(-spread, spread);
  command[kAxes - 1] = random.next(-0.2f, 1.2f);  // thrust
  if (k % 37 == 0) command[k % kAxes] = std::numeric_limits<float>::quiet_NaN();
  if (k % 41 == 0) command[(k + 1) % kAxes] = -std::numeric_limits<float>::infinity();
  if (k % 43 == 0) command[(k + 2) % kAxes] = 1e30f;
}

struct Case {
  const char* name;
  mixer::Algorithm algorithm;
  mixer::Airmode airmode;
};

constexpr Case kCases[] = {
    {"clip", mixer::Algorithm::Clip, mixer::Airmode::Disabled},
    {"px4_airmode0", mixer::Algorithm::Px4, mixer::Airmode::Disabled},
    {"px4_airmode1", mixer::Algorithm::Px4, mixer::Airmode::RollPitch},
    {"px4_airmode2", mixer::Algorithm::Px4, mixer::Airmode::RollPitchYaw},
    {"px4ca_airmode1", mixer::Algorithm::Px4Ca, mixer::Airmode::RollPitch},
    {"prioritized", mixer::Algorithm::Prioritized, mixer::Airmode::Disabled},
};
constexpr int kCaseCount = sizeof kCases / sizeof kCases[0];

// MIXER_ALGORITHM=Clip (Px4, Px4Ca, Prioritized): an image that links that algorithm alone
// and mixes its cases only; without it, one Mixer type linking all, chosen by config.
#if defined(MIXER_ALGORITHM)
using FirmwareMixer = mixer::Mixer<kRotors, kAxes, mixer::Algorithm::MIXER_ALGORITHM>;
constexpr bool linked(mixer::Algorithm a) { return a == mixer::Algorithm::MIXER_ALGORITHM; }
#else
using FirmwareMixer = mixer::Mixer<kRotors, kAxes>;
constexpr bool linked(mixer::Algorithm) { return true; }
#endif

constexpr mixer::MixerConfig config_of(const Case& c) {
  mixer::MixerConfig config{};
  config.algorithm = c.algorithm;
  config.airmode = c.airmode;
  return config;
}

// The Mixer of case I: a constexpr object (in .rodata: tests/test_firmware.py reads nm),
// built at compile time, the prioritized one included (its set-up is constexpr too, so
// the image links none of it).
template <int I>
struct CaseMixer {
  static constexpr FirmwareMixer kMixer{kTables, config_of(kCases[I])};
};

#if defined(MIXER_TARGET)
volatile std::uint32_t* const kSysTick = reinterpret_cast<volatile std::uint32_t*>(0xE000E010u);
constexpr int kRepeats = 40;  // SysTick ticks at 25 MHz: one per 40 instructions

std::uint32_t ticks_of(const FirmwareMixer& mix, mixer::MixerState<kRotors>& state,
                       const float (&command)[kAxes], mixer::MixResult<kRotors, kAxes>& out,
                       bool empty) {
  kSysTick[2] = 0u;  // CVR: restart from the reload value
  const std::uint32_t start = kSysTick[2];
  for (int r = 0; r < kRepeats; ++r) {
    if (!empty) mix.mix(state, command, 0.0025f, out);
    __asm volatile("" ::: "memory");
  }
  const std::uint32_t end = kSysTick[2];
  return (start - end) & 0x00FFFFFFu;  // counts down
}
#endif

// The dt of vector k: the control period, except a few that are invalid (NaN, negative), so
// that the cycles which reject dt (the clip cycle's rare path) run too.
float dt_of(int k) {
  if (k % 47 == 5) return std::numeric_limits<float>::quiet_NaN();
  return k % 53 == 7 ? -1.0f : 0.0025f;
}

// One mix call, out of line: its frame (Mixer::mix and what the compiler inlined into it) and
// those of its callees are the stack of a mix call, measured below and bounded statically by
// tools/stack_usage.py from the linked image (tools/firmware_report.py, tests/test_firmware.py).
__attribute__((noinline)) void mix_call(const FirmwareMixer& mix, mixer::MixerState<kRotors>& state,
                                        const float (&command)[kAxes], float dt,
                                        mixer::MixResult<kRotors, kAxes>& out) {
  mix.mix(state, command, dt, out);
}

#if defined(MIXER_TARGET)
// The stack one mix call used, in bytes: the words below this function's stack pointer are
// painted, mix_call runs, and the lowest word no longer painted is as deep as it went (a
// word written with the paint value itself would be missed: 1 in 2^32 per word).
constexpr std::uint32_t kPaint = 0x5AC3E17Bu;
constexpr int kPaintWords = 4096;  // 16 KB below the caller: far more than any mix needs

__attribute__((noinline)) std::uint32_t stack_of_mix(const FirmwareMixer& mix,
                                                     mixer::MixerState<kRotors>& state,
                                                     const float (&command)[kAxes], float dt,
                                                     mixer::MixResult<kRotors, kAxes>& out) {
  std::uint32_t* sp;
  __asm volatile("mov %0, sp" : "=r"(sp));
  volatile std::uint32_t* const bottom = sp - kPaintWords;  // volatile: no memset call here
  for (int i = 0; i < kPaintWords; ++i) bottom[i] = kPaint;
  mix_call(mix, state, command, dt, out);
  int untouched = 0;
  while (untouched < kPaintWords && bottom[untouched] == kPaint) ++untouched;
  return 4u * static_cast<std::uint32_t>(kPaintWords - untouched);
}
#endif

// The test vectors through `mix`; prints the hash line (and on the target the instructions
// and the stack).
void run_case(const Case& c, const FirmwareMixer& mix) {
  mixer::MixerState<kRotors> state;
  mixer::MixResult<kRotors, kAxes> out{};
  std::uint64_t hash = result_hash::kStart;
#if defined(MIXER_TARGET)
  std::uint64_t total = 0u, worst = 0u, stack = 0u, deepest = 0u;
#endif
  for (int k = 0; k < kVectors; ++k) {
    state.stopped[1 % kRotors] = k >= kVectors / 2;  // the second half: rotor 1 failed
    float command[kAxes];
    command_of(k, command);
#if defined(MIXER_TARGET)
    const std::uint64_t used = stack_of_mix(mix, state, command, dt_of(k), out);
    if (used > stack) stack = used, deepest = static_cast<std::uint64_t>(k);
#else
    mix_call(mix, state, command, dt_of(k), out);
#endif
    hash = result_hash::add(hash, out);
#if defined(MIXER_TARGET)
    mixer::MixResult<kRotors, kAxes> scratch{};
    const std::uint32_t busy = ticks_of(mix, state, command, scratch, false);
    const std::uint32_t idle = ticks_of(mix, state, command, scratch, true);
    const std::uint64_t per_mix = (static_cast<std::uint64_t>(busy - idle) * 40u) / kRepeats;
    total += per_mix;
    worst = per_mix > worst ? per_mix : worst;
#endif
  }
  print_line(c.name, " ", hash, 0u, true);
#if defined(MIXER_TARGET)
  print_line(c.name, " instructions ", total / kVectors, worst, false);
  print_line(c.name, " stack ", stack, deepest, false);
#endif
}

template <int I>
void run_cases() {
  if constexpr (I < kCaseCount) {
    if constexpr (linked(kCases[I].algorithm)) {
      run_case(kCases[I], CaseMixer<I>::kMixer);
    }
    run_cases<I + 1>();
  }
}

}  // namespace

int run_vectors() {
#if defined(MIXER_NO_MIX)  // the same harness with no mixer: tools/firmware_report.py's baseline
  float command[kAxes];
  command_of(0, command);
  print_line("none", " ", result_hash::fnv1a(0u, command, sizeof command), 0u, true);
  return 0;
#endif
#if defined(MIXER_TARGET)
  kSysTick[1] = 0x00FFFFFFu;  // RVR
  kSysTick[2] = 0u;
  kSysTick[0] = 0x5u;  // CSR: enable, processor clock, no interrupt
#endif
  run_cases<0>();
  return 0;
}

#if !defined(MIXER_TARGET)
int main() { return run_vectors(); }
#endif
