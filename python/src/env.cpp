#include "env.hpp"

#include <algorithm>
#include <memory>
#include <mutex>

#include "learning/vehicle_batch.hpp"

namespace octosim::python {

using nlohmann::json;

namespace {

// The run config's errors as octosim.run raises them; the options' with "option " before each.
[[noreturn]] void raise(const learning::SetupError& e) {
  if (!e.config.empty()) throw BadInput{e.config, ""};
  throw BadInput{e.options, "option "};
}

class EnvCore {
 public:
  EnvCore(const py::object& config, const py::object& options, int n, int threads) {
    if (n < 1) throw BadInput{{{"", "n: must be >= 1, got " + std::to_string(n)}}, ""};
    if (threads < 1) throw BadInput{{{"", "threads: must be >= 1, got " + std::to_string(threads)}}, ""};
    const json config_doc = document_of(config);
    const json options_doc = document_of(options);
    try {
      setup_ = std::make_shared<const learning::EnvSetup>(config_doc, options_doc);
    } catch (const learning::SetupError& e) {
      raise(e);
    }
    batch_ = std::make_unique<learning::VehicleBatch>(setup_, n, threads);
  }

  int n() const { return batch_->size(); }
  int action_size() const { return setup_->action_size(); }

  void reset(const std::vector<std::uint64_t>& seeds) {
    if (static_cast<int>(seeds.size()) != n())
      throw py::value_error("seeds: need " + std::to_string(n()) + ", got " + std::to_string(seeds.size()));
    guarded([&] { batch_->reset(seeds.data()); });
  }

  void reset_next() {
    guarded([&] { batch_->reset_next(); });
  }

  /// Every vehicle one step: `actions` n × action_size (or action_size for n = 1), any real dtype.
  void step(const py::array_t<double, py::array::c_style | py::array::forcecast>& actions) {
    const auto want = static_cast<py::ssize_t>(n()) * action_size();
    // (n, a), or (a,) for n = 1: a flat (n·a,) array is refused, since nothing says where a row ends.
    if (actions.size() != want || (actions.ndim() == 2 && actions.shape(1) != action_size()) ||
        actions.ndim() > 2 || (actions.ndim() == 1 && n() > 1))
      throw py::value_error("actions: must have shape (" + std::to_string(n()) + ", " +
                            std::to_string(action_size()) + "), got " + shape_text(actions));
    const double* a = actions.data();
    guarded([&] { batch_->step(a); });
  }

  /// One vehicle's step with its results, for the single environment's loop: (obs, reward,
  /// terminated, truncated), obs a new array.
  py::tuple step_one(const py::array_t<double, py::array::c_style | py::array::forcecast>& action) {
    if (n() != 1 || action.size() != action_size() || action.ndim() != 1)
      throw py::value_error("action: must have shape (" + std::to_string(action_size()) + ",), got " +
                            shape_text(action));
    const auto lock = hold();
    try {
      batch_->step(action.data());  // one vehicle's few microseconds: not worth the GIL's round trip
    } catch (const learning::SetupError& e) {
      raise(e);
    }
    return py::make_tuple(obs_copy(0), batch_->reward()[0], batch_->terminated()[0], batch_->truncated()[0]);
  }

  py::array obs_copy(int i) const {
    return py::array_t<double>(
        learning::EnvSetup::kObservation,
        batch_->obs() + static_cast<std::size_t>(i) * learning::EnvSetup::kObservation);
  }

  const learning::VehicleBatch& batch() const { return *batch_; }
  const learning::EnvSetup& setup() const { return *setup_; }

  /// Held while the vehicles are stepped, reset or read whole (with the GIL released first where
  /// the work is long).
  std::unique_lock<std::mutex> hold() const { return std::unique_lock<std::mutex>(busy_); }

  void check(int i) const {
    if (i < 0 || i >= n())
      throw py::index_error("vehicle " + std::to_string(i) + " of " + std::to_string(n()));
  }

 private:
  // One call at a time steps or resets the vehicles: two Python threads may hold one environment.
  // The lock is taken with the GIL released and let go before it is taken back, so neither waits
  // for the other while holding both.
  template <class F>
  void guarded(F&& f) {
    try {
      py::gil_scoped_release release;
      const auto lock = hold();
      f();
    } catch (const learning::SetupError& e) {
      raise(e);
    }
  }

  static std::string shape_text(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
    return s + (a.ndim() == 1 ? ",)" : ")");
  }

  std::shared_ptr<const learning::EnvSetup> setup_;
  std::unique_ptr<learning::VehicleBatch> batch_;
  mutable std::mutex busy_;
};

// A read-only view on the batch's array, kept alive by the core.
template <class T>
py::array view(const py::object& self, const T* data, std::vector<py::ssize_t> shape) {
  std::vector<py::ssize_t> strides(shape.size(), static_cast<py::ssize_t>(sizeof(T)));
  if (shape.size() == 2) strides[0] = shape[1] * static_cast<py::ssize_t>(sizeof(T));
  py::array a(py::dtype::of<T>(), shape, strides, data, self);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

}  // namespace

void register_env(py::module_& m) {
  py::class_<EnvCore>(m, "_EnvCore")
      .def(py::init<const py::object&, const py::object&, int, int>(), py::arg("config"), py::arg("options"),
           py::arg("n") = 1, py::arg("threads") = 1)
      .def("reset", &EnvCore::reset, py::arg("seeds"))
      .def("reset_next", &EnvCore::reset_next)
      .def("step", &EnvCore::step, py::arg("actions"))
      .def("step_one", &EnvCore::step_one, py::arg("action"))
      .def_property_readonly("n", &EnvCore::n)
      .def_property_readonly("action_size", &EnvCore::action_size)
      .def_property_readonly("obs_size", [](const EnvCore&) { return learning::EnvSetup::kObservation; })
      .def_property_readonly("action_low", [](const EnvCore& c) { return c.setup().action_low(); })
      .def_property_readonly("action_high", [](const EnvCore& c) { return c.setup().action_high(); })
      .def_property_readonly(
          "dt",
          [](const EnvCore& c) { return c.setup().options().control_steps * c.setup().base().dt_control; })
      .def_property_readonly(
          "options", [](const EnvCore& c) { return to_python(learning::to_json(c.setup().options())); })
      .def_property_readonly("config",
                             [](const EnvCore& c) { return to_python(config::to_json(c.setup().base())); })
      .def_property_readonly("obs",
                             [](py::object self) {
                               const auto& c = self.cast<const EnvCore&>();
                               return view(self, c.batch().obs(), {c.n(), learning::EnvSetup::kObservation});
                             })
      .def_property_readonly("reward",
                             [](py::object self) {
                               const auto& c = self.cast<const EnvCore&>();
                               return view(self, c.batch().reward(), {c.n()});
                             })
      .def_property_readonly("terminated",
                             [](py::object self) {
                               const auto& c = self.cast<const EnvCore&>();
                               return view(self, c.batch().terminated(), {c.n()});
                             })
      .def_property_readonly("truncated",
                             [](py::object self) {
                               const auto& c = self.cast<const EnvCore&>();
                               return view(self, c.batch().truncated(), {c.n()});
                             })
      .def(
          "obs_of",
          [](const EnvCore& c, int i) {
            c.check(i);
            const auto lock = c.hold();
            return c.obs_copy(i);
          },
          py::arg("i"))
      .def(
          "reason",
          [](const EnvCore& c, int i) {
            c.check(i);
            return c.batch().episode(i).reason();
          },
          py::arg("i"))
      .def(
          "time",
          [](const EnvCore& c, int i) {
            c.check(i);
            return c.batch().episode(i).time();
          },
          py::arg("i"))
      .def(
          "episode_steps",
          [](const EnvCore& c, int i) {
            c.check(i);
            return c.batch().episode(i).steps();
          },
          py::arg("i"))
      .def(
          "seed_of",
          [](const EnvCore& c, int i) {
            c.check(i);
            return c.batch().current_seed(i);
          },
          py::arg("i"))
      .def("states",
           [](const EnvCore& c) {  // every vehicle's true state, n × 20, in one array
             const auto lock = c.hold();
             py::array_t<double> out(
                 {static_cast<py::ssize_t>(c.n()), static_cast<py::ssize_t>(sim::kStates)});
             double* p = out.mutable_data();
             for (int i = 0; i < c.n(); ++i, p += sim::kStates)
               std::copy_n(c.batch().episode(i).state().data(), sim::kStates, p);
             return out;
           })
      .def(
          "state",
          [](const EnvCore& c, int i) {
            c.check(i);
            const auto lock = c.hold();
            const sim::PlantState& s = c.batch().episode(i).state();
            return py::array_t<double>(static_cast<py::ssize_t>(s.size()), s.data());
          },
          py::arg("i"));
}

}  // namespace octosim::python
