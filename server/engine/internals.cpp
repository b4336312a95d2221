#include "engine/internals.hpp"

#include <cmath>

namespace octosim::engine {

std::optional<control::Axis> axis_from_name(std::string_view name) {
  for (std::size_t i = 0; i < control::kAxes; ++i)
    if (name == control::kAxisNames[i]) return static_cast<control::Axis>(i);
  return std::nullopt;
}

bool take_internals(const Simulation& sim, control::ControllerType controller, control::Axis axis,
                    InternalsSnapshot& out) {
  if (!sim.internals(axis, out.in)) return false;
  out.controller = controller;
  out.step = sim.step_index() - 1;
  out.t = static_cast<double>(out.step) * sim.dt_control();  // as the step loop computes it
  return true;
}

long long step_at(const config::RunConfig& config, double t) {
  return std::llround(t / config.dt_control);
}

namespace {
/// Keeps the last row recorded.
struct LastRow final : TelemetrySink {
  std::optional<TelemetryRow> kept;
  void row(const TelemetryRow& r) override { kept = r; }
};
}  // namespace

Reflight fly_to_step(const config::RunConfig& config, long long step, control::Axis axis) {
  Reflight r;
  Simulation sim(config);
  LastRow last;
  sim.advance(step + 1, &last);
  r.outcome = sim.outcome();
  r.row = std::move(last.kept);
  r.reached = sim.step_index() == step + 1;
  if (r.reached) r.has_snapshot = take_internals(sim, config.controller.type, axis, r.snapshot);
  return r;
}

}  // namespace octosim::engine
