// Float-only translation unit. Every standard header the mixer uses is included first;
// then the C float functions are poisoned, so any later use of sinf, sqrtf, fabsf, ... in
// a mixer header is a compile error (the mixer calls the std:: overloads, which <cmath>
// already defined before the pragma). The double C functions cannot be poisoned this way
// (std::sqrt shares the name sqrt); -Wdouble-promotion -Werror and the symbol check in
// tests/test_cpp_mixer_build.py (no sqrt, sin, ... in this object) cover them instead.
// The explicit instantiations make the compiler check every function body.
// -DMIXER_SELFTEST_POISON / -DMIXER_SELFTEST_PROMOTION add one offending line each: the
// test suite checks that those builds fail, i.e. that the two guards really bite.
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>

#include <Eigen/Core>
#include <Eigen/Geometry>

#pragma GCC poison sinf cosf tanf asinf acosf atanf atan2f sqrtf cbrtf fabsf fminf fmaxf
#pragma GCC poison floorf ceilf roundf truncf fmodf expf exp2f logf log2f log10f powf hypotf

#include "mixer/mixer.hpp"

#ifdef MIXER_SELFTEST_POISON
inline float poisoned(float x) { return sqrtf(x); }
#endif
#ifdef MIXER_SELFTEST_PROMOTION
inline double promoted(float x) { return x * 0.5; }
#endif

template class mixer::Mixer<1, 1>;
template class mixer::Mixer<4, 4>;
template class mixer::Mixer<8, 4>;
template class mixer::Mixer<6, 6>;
template class mixer::Mixer<16, 6>;
template void mixer::mix<8, 4>(const mixer::MixerTables<8, 4>&, const mixer::MixerConfig&,
                               mixer::MixerState<8>&, const float (&)[4], float,
                               mixer::MixResult<8, 4>&);
template Eigen::Matrix<float, 6, 4> mixer::allocation_matrix<float, 4>(
    const mixer::RotorGeometry<float> (&)[4]);
