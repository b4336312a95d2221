#include "engine/internals.hpp"

#include <cmath>
#include <stdexcept>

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

ReflightCursor::ReflightCursor(const config::RunConfig& config)
    : controller_(config.controller.type), sim_(config) {}

Reflight ReflightCursor::fly_to(long long step, control::Axis axis) {
  if (step < last_step()) throw std::logic_error("ReflightCursor: cannot fly back");
  Reflight r;
  sim_.advance(step + 1 - sim_.step_index(), &rows_);
  r.outcome = sim_.outcome();
  r.row = rows_.kept;
  r.reached = sim_.step_index() == step + 1;
  if (r.reached) r.has_snapshot = take_internals(sim_, controller_, axis, r.snapshot);
  return r;
}

Reflight fly_to_step(const config::RunConfig& config, long long step, control::Axis axis) {
  return ReflightCursor(config).fly_to(step, axis);
}

}  // namespace octosim::engine
