// The engines of Mixer<N, 6> for N = 1..8 (mixer_engine.hpp): one of the four translation
// units that instantiate the 32 (N, M) engines, so that they build in parallel.
#include <utility>

#include "mixer_engine.hpp"

namespace mixer_binding {

BuildTable rows_6_small() { return build_table<6, 1>(std::make_index_sequence<8>{}); }

}  // namespace mixer_binding
