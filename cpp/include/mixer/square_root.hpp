// Square root by plain float arithmetic, for the prioritized allocator's tie-break
// (least_distance.hpp; the table set-up, constexpr, takes sqrt_strict): std::sqrt keeps a
// call to sqrtf for a negative argument (errno), which drags errno and newlib's reentrancy
// data into a firmware image (tests/test_firmware.py forbids both). An exponent-halving
// first guess and four Newton steps y = (y + x / y) / 2: within an ulp or two of the exact
// root.
#pragma once

#include "mixer/fp_strict.hpp"

#include <cstdint>
#include <cstring>

MIXER_FP_STRICT_BEGIN
namespace mixer {

// x >= 0 finite; 0 for x <= 0 or NaN.
inline float square_root(float x) {
  if (!(x > 0.0f)) return 0.0f;
  std::uint32_t bits = 0u;
  std::memcpy(&bits, &x, sizeof bits);
  bits = (bits >> 1) + 0x1fbd1df5u;  // halves the exponent: within 4 % of the root
  float y = 0.0f;
  std::memcpy(&y, &bits, sizeof y);
  for (int k = 0; k < 4; ++k) y = 0.5f * (y + x / y);
  return y;
}

MIXER_FP_STRICT_END
}  // namespace mixer
