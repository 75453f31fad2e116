// Binds the prioritized allocator's settings (docs/prioritized.md section 2; mixer/config.hpp)
// as properties of mixer_py._core.Mixer: budget and yaw_reserve (floats in [0, 1]) and order
// (the four group names, a permutation). Bad values raise ValueError and change nothing.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "mixer/config.hpp"
#include "mixer/types.hpp"
#include "mixer_store.hpp"

namespace mixer_binding {
namespace {

const char* const kGroups[4] = {"attitude", "thrust", "yaw", "force"};  // by mixer::Group value

template <float mixer::MixerConfig::*Field>
void checked_float(py::class_<Store>& c, const char* name, const char* doc) {
  c.def_property(
      name, [](const Store& s) { return s.config.*Field; },
      [](Store& s, float value) {
        mixer::MixerConfig config = s.config;
        config.*Field = value;
        mixer::validate_config(config);  // the installed MIXER_ENSURE handler raises
        configure(s, config);
      },
      doc);
}

std::vector<std::string> get_order(const Store& s) {
  std::vector<std::string> names;
  for (const mixer::Group g : s.config.order) names.emplace_back(kGroups[static_cast<int>(g)]);
  return names;
}

void set_order(Store& s, const std::vector<std::string>& names) {
  const std::string expected = "order must name attitude, thrust, yaw and force once each";
  require(names.size() == 4, expected);
  mixer::MixerConfig config = s.config;
  unsigned seen = 0u;
  for (std::size_t k = 0; k < 4; ++k) {
    int g = 0;
    while (g < 4 && names[k] != kGroups[g]) ++g;
    require(g < 4, expected + " (unknown group '" + names[k] + "')");
    require((seen & (1u << g)) == 0u, expected + " ('" + names[k] + "' twice)");
    seen |= 1u << g;
    config.order[k] = static_cast<mixer::Group>(g);
  }
  configure(s, config);
}

}  // namespace

void bind_prioritized(py::class_<Store>& c) {
  checked_float<&mixer::MixerConfig::budget>(
      c, "budget", "prioritized: thrust may rise to d_t + budget (1 - d_t), [0, 1]");
  checked_float<&mixer::MixerConfig::yaw_reserve>(
      c, "yaw_reserve", "prioritized: yaw kept up to this before thrust, [0, 1]");
  c.def_property("order", &get_order, &set_order,
                 "prioritized: the group order, a permutation of attitude, thrust, yaw, force");
}

}  // namespace mixer_binding
