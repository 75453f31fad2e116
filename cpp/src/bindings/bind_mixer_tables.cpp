// Builds a Mixer's store (mixer_store.hpp) from numpy tables: shapes, finiteness in float32,
// the axis subset and the output limits are checked here (ValueError), then the m given
// columns are scattered to the six padded ones (zero columns for the absent axes); which of
// them the Mixer<N, 4> or Mixer<N, 6> that runs takes: width, padded, column (mixer_store.hpp).
// That Mixer (the store's engine, mixer_engine.hpp) is built here, and configured by setters.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "mixer/checked_tables.hpp"
#include "mixer/config.hpp"
#include "mixer/tables.hpp"
#include "mixer_engine.hpp"
#include "mixer_store.hpp"

namespace mixer_binding {
namespace {

using mixer::kMaxAxes;
const char* const kAxisNames[kMaxAxes] = {"roll", "pitch", "yaw", "fx", "fy", "thrust"};

// Copies an array of shape (rows,) or (rows, cols) into out[r * stride + c], as float32.
void copy_table(const Doubles& a, const Shape& shape, const char* name, float* out, int stride) {
  std::string text;
  for (const py::ssize_t w : shape) text += (text.empty() ? "" : ", ") + std::to_string(w);
  require(Shape(a.shape(), a.shape() + a.ndim()) == shape,
          std::string(name) + " must have shape (" + text + (shape.size() == 1 ? ",)" : ")"));
  const py::ssize_t cols = shape.size() == 2 ? shape[1] : 1;
  for (py::ssize_t k = 0; k < a.size(); ++k) {
    float& value = out[(k / cols) * stride + k % cols];
    value = static_cast<float>(a.data()[k]);
    require(mixer::is_finite(value), std::string(name) + " must be finite in float32");
  }
}

}  // namespace

Store make_store(const std::vector<std::string>& axes, const Doubles& mix, const Doubles& eff,
                 const Doubles& out_min, const Doubles& out_max, const py::object& scales) {
  Store s;
  s.m = static_cast<int>(axes.size());
  require(s.m >= 1 && s.m <= kMaxAxes, "axis count M must be in [1, 6]");
  for (int j = 0, last = -1; j < s.m; ++j) {
    while (++last < kMaxAxes && axes[static_cast<std::size_t>(j)] != kAxisNames[last]) {}
    require(last < kMaxAxes, "axes must be a subset of roll, pitch, yaw, fx, fy, thrust, in order");
    s.axis[j] = last;
  }
  // The Mixer's columns: the m axes, and for m < 4 the first absent ones, in Axis order.
  s.width = s.m <= 4 ? 4 : kMaxAxes;
  for (int a = 0, c = 0, j = 0, pad = s.width - s.m; a < kMaxAxes && c < s.width; ++a) {
    const bool given = j < s.m && s.axis[j] == a;
    if (given) s.column[j++] = c;
    if (given || pad-- > 0) s.padded[c++] = a;
  }
  s.n = mix.ndim() == 2 ? static_cast<int>(mix.shape(0)) : 0;
  require(s.n >= 1 && s.n <= kRotors,
          "mix must have shape (N, M) with N in [1, " + std::to_string(kRotors) + "]");
  const py::ssize_t n = s.n, m = s.m;
  mixer::MixerTables<kRotors, kMaxAxes> given{};  // the m given columns first
  copy_table(mix, {n, m}, "mix", &given.mix[0][0], kMaxAxes);
  copy_table(eff, {m, n}, "effectiveness", &given.effectiveness[0][0], kRotors);
  copy_table(out_min, {n}, "output_min", s.t.output_min, 1);
  copy_table(out_max, {n}, "output_max", s.t.output_max, 1);
  const py::object ones = py::module_::import("numpy").attr("ones")(m);
  copy_table(Doubles::ensure(scales.is_none() ? ones : scales), {m}, "scales", given.scales, 1);
  for (int a = 0; a < kMaxAxes; ++a) {
    s.t.axes[a] = static_cast<mixer::Axis>(a), s.t.scales[a] = 1.0f;
  }
  for (int j = 0; j < s.m; ++j) {  // scatter to the padded columns
    for (int i = 0; i < s.n; ++i) {
      s.t.mix[i][s.axis[j]] = given.mix[i][j];
      s.t.effectiveness[s.axis[j]][i] = given.effectiveness[j][i];
    }
    s.t.scales[s.axis[j]] = given.scales[j];
  }
  for (int i = 0; i < s.n; ++i) {
    const float lo = s.t.output_min[i], hi = s.t.output_max[i];
    require(-1.0f <= lo && lo <= hi && hi <= 1.0f, "need -1 <= output_min <= output_max <= 1");
  }
  // The C++ checks as well (overflow bounds, scales, an all-zero mix): a table the Mixer
  // would fall back on is refused here, at construction (the handler raises ValueError).
  mixer::CheckedTables<kRotors, kMaxAxes> checked;
  mixer::check_tables(s.t, checked);
  s.engine = build_engine(s);  // once: the calls reuse it (mixer_engine.hpp)
  return s;
}

// Mixer<n, width>'s builder: 4 tables of 8 (mixer_engine.hpp), made once.
std::shared_ptr<RowEngine> build_engine(const Store& s) {
  static const std::array<BuildTable, 4> builds{rows_4_small(), rows_4_large(), rows_6_small(),
                                                rows_6_large()};
  const std::size_t table = (s.width == 4 ? 0u : 2u) + (s.n > 8 ? 1u : 0u);
  return builds[table][static_cast<std::size_t>((s.n - 1) % 8)](s);
}

void configure(Store& s, const mixer::MixerConfig& config) {
  s.config = config;
  if (s.engine.use_count() == 1) {
    s.engine->set_config(config);
  } else {  // another holder runs on it or keeps it (the GIL is held: the count is exact)
    s.engine = build_engine(s);
  }
}

}  // namespace mixer_binding
