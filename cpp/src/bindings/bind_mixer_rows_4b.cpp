// The engines of Mixer<N, 4> for N = 9..16 (mixer_engine.hpp): one of the four translation
// units that instantiate the 32 (N, M) engines, so that they build in parallel.
#include <utility>

#include "mixer_engine.hpp"

namespace mixer_binding {

BuildTable rows_4_large() { return build_table<4, 9>(std::make_index_sequence<8>{}); }

}  // namespace mixer_binding
