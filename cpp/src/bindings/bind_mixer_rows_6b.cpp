// The row loops of Mixer<N, 6> for N = 9..16 (mixer_rows.hpp): one of the four translation
// units that instantiate the 32 (N, M) loops, so that they build in parallel.
#include <utility>

#include "mixer_rows.hpp"

namespace mixer_binding {

RowTable rows_6_large() { return row_table<6, 9>(std::make_index_sequence<8>{}); }

}  // namespace mixer_binding
