// sqrt for a constant expression (fp_strict.hpp's sqrt_strict at compile time, where GCC
// folds __builtin_sqrtf but Clang does not): correctly rounded, in integer arithmetic. For
// x = m 2^e (m integer, e made even), sqrt(x) = sqrt(m 2^30) 2^((e - 30) / 2): the integer
// square root s of m 2^30 has 27 or 28 bits, and s with a sticky bit for the remainder
// rounds to the nearest float exactly as IEEE 754 does (no tie is possible for a square
// root). Not used at run time.
#pragma once

#include <cstdint>

namespace mixer {
namespace detail {

constexpr std::uint64_t isqrt64(std::uint64_t n) {  // floor(sqrt(n)), bit by bit
  std::uint64_t root = 0u;
  for (int bit = 31; bit >= 0; --bit) {
    const std::uint64_t trial = root | (std::uint64_t{1} << bit);
    if (trial * trial <= n) root = trial;
  }
  return root;
}

constexpr float sqrt_constexpr(float x) {
  const auto bits = __builtin_bit_cast(std::uint32_t, x);
  if (x == 0.0f || x != x || bits == 0x7f800000u) return x;  // +-0, NaN, +inf
  if (x < 0.0f) return __builtin_nanf("");
  int e = static_cast<int>((bits >> 23) & 0xffu);
  std::uint64_t m = bits & 0x7fffffu;
  if (e == 0) {
    e = 1;  // subnormal: no implicit bit
  } else {
    m |= 0x800000u;
  }
  e -= 150;  // x = m 2^e
  while (m < 0x800000u) {  // a subnormal: normalized, so that s keeps 25 bits or more
    m <<= 1;
    e -= 1;
  }
  if (e % 2 != 0) {
    m <<= 1;
    e -= 1;
  }
  const std::uint64_t scaled = m << 30;
  std::uint64_t s = isqrt64(scaled);
  const bool sticky = s * s != scaled;
  int exponent = (e - 30) / 2;  // sqrt(x) = (s + fraction) 2^exponent
  int length = 0;
  while ((s >> length) != 0u) ++length;
  const int drop = length - 24;  // >= 0: s has at least 25 bits for any float x > 0
  const std::uint64_t kept = s >> drop;
  const std::uint64_t rest = s & ((std::uint64_t{1} << drop) - 1u);
  const std::uint64_t half = std::uint64_t{1} << (drop - 1);
  std::uint64_t mantissa = kept;
  if (rest > half || (rest == half && (sticky || (kept & 1u) != 0u))) ++mantissa;
  exponent += drop;
  if (mantissa == (std::uint64_t{1} << 24)) {
    mantissa >>= 1;
    ++exponent;
  }
  const auto field = static_cast<std::uint32_t>(exponent + 23 + 127);
  const std::uint32_t out = (field << 23) | (static_cast<std::uint32_t>(mantissa) & 0x7fffffu);
  return __builtin_bit_cast(float, out);
}

}  // namespace detail
}  // namespace mixer
