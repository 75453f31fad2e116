// Runs cycles of mixer/mix.hpp on a Mixer's store (mixer_store.hpp): mix_one and mix_batch.
// The row loop (mixer_rows.hpp) of the store's engine (mixer_engine.hpp) runs without the
// GIL, on the commands as given (float32) or converted row by row (any other dtype, read as
// float64), and writes into the result arrays allocated here: no copy of the commands, none
// of the results.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "mixer_engine.hpp"
#include "mixer_rows.hpp"
#include "mixer_store.hpp"

namespace mixer_binding {
namespace {

// Commands of shape (M,) or (K, M): float32 as they are (contiguous), any other numeric dtype
// as float64, converted to float32 in the row loop (mixer_rows.hpp: to_float).
struct Commands {
  Floats f32{Shape{0}};
  Doubles f64{Shape{0}};
  bool single = false;
  const py::array& array() const { return single ? static_cast<const py::array&>(f32) : f64; }
};

Commands as_commands(const py::handle& obj, int m, int ndim) {
  Commands c;
  c.single = py::isinstance<py::array_t<float>>(obj);
  if (c.single) {
    c.f32 = Floats::ensure(obj);
  } else {
    c.f64 = Doubles::ensure(obj);
    require(bool(c.f64), "commands must be a numeric array");
  }
  const py::array& a = c.array();
  const std::string expected = ndim == 1 ? "(M,)" : "(K, M)";
  require(a.ndim() == ndim && a.shape(ndim - 1) == m,
          "commands must have shape " + expected + " with M = " + std::to_string(m));
  return c;
}

// The result arrays as views of one numpy allocation: one malloc per call, not seven, which
// glibc then reuses (seven live blocks of a few MB are returned to the kernel on free and
// page-faulted in again on the next call: that cost more than the mixing).
// The Mixer keeps the last call's block (Store::spare) and takes it again when nothing
// else refers to it any more (every result array dropped) and it is of the size needed:
// a fresh block of a large batch costs the kernel's zeroing of every page on first touch,
// about as much as the mixing itself; the spare is released with the Mixer.
class Block {
 public:
  Block(py::object& spare, std::size_t bytes) : bytes_(reuse(spare, bytes)) { spare = bytes_; }
  template <typename T>
  py::array_t<T> take(const Shape& shape) {
    py::ssize_t count = 1;
    for (const py::ssize_t w : shape) count *= w;
    T* data = reinterpret_cast<T*>(bytes_.mutable_data() + used_);
    used_ += count * static_cast<py::ssize_t>(sizeof(T));
    return py::array_t<T>(shape, data, bytes_);  // a view: the block is its base
  }

 private:
  static py::array_t<std::uint8_t> reuse(const py::object& spare, std::size_t bytes) {
    const auto size = static_cast<py::ssize_t>(bytes);
    if (spare && spare.ref_count() == 1 && py::len(spare) == static_cast<std::size_t>(size)) {
      return py::reinterpret_borrow<py::array_t<std::uint8_t>>(spare);
    }
    return py::array_t<std::uint8_t>(size);
  }

  py::array_t<std::uint8_t> bytes_;
  py::ssize_t used_ = 0;
};

}  // namespace

py::object run(Store& s, const py::object& type, const py::handle& commands, double dt,
               int ndim) {
  require(std::isfinite(dt) && dt >= 0.0, "dt must be finite and >= 0 (s)");
  const Commands c = as_commands(commands, s.m, ndim);
  const py::ssize_t k = ndim == 1 ? 1 : c.array().shape(0);
  const auto shape = [&](int w) { return ndim == 1 ? Shape{w} : Shape{k, w}; };
  const py::ssize_t kn = k * s.n, km = k * s.m;
  Block b(s.spare, static_cast<std::size_t>((2 * kn + 2 * km + k) * 4 + km + kn));
  auto out = b.take<float>(shape(s.n)), thrust = b.take<float>(shape(s.n));
  auto achieved = b.take<float>(shape(s.m)), unallocated = b.take<float>(shape(s.m));
  auto flags = b.take<std::uint32_t>(Shape{k});  // 4-byte entries first: aligned
  auto saturation = b.take<std::int8_t>(shape(s.m));
  auto motor_limit = b.take<std::int8_t>(shape(s.n));
  const Rows rows{c.single ? c.f32.data() : nullptr, c.single ? nullptr : c.f64.data(), k,
                  static_cast<float>(dt), out.mutable_data(), thrust.mutable_data(),
                  achieved.mutable_data(), unallocated.mutable_data(), saturation.mutable_data(),
                  motor_limit.mutable_data(), flags.mutable_data()};
  const std::shared_ptr<const RowEngine> engine = s.engine;  // alive if configure() replaces it
  mixer::MixerState<kRotors> state = s.state;
  {
    py::gil_scoped_release release;
    engine->run(state, rows);
  }
  s.state = state;
  const py::object f = ndim == 1 ? py::object(py::int_(flags.at(0))) : py::object(flags);
  return type(out, thrust, achieved, unallocated, saturation, motor_limit, f);
}

}  // namespace mixer_binding
