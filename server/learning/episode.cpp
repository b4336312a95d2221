#include "learning/episode.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/controller_factory.hpp"
#include "engine/allocation_feedback.hpp"
#include "engine/flight_schedule.hpp"
#include "engine/ground_contact.hpp"
#include "engine/navigation.hpp"
#include "learning/attitude_loop.hpp"
#include "sim/disturbances.hpp"
#include "sim/esc.hpp"
#include "sim/reference.hpp"
#include "sim/thrust_allocator.hpp"

namespace octosim::learning {

struct Vehicle {
  explicit Vehicle(config::RunConfig c, const EnvOptions& o)
      : config(std::move(c)),
        plant(config.plant),
        allocator(plant.effectiveness(), config.plant.thrust_max),
        dist(config.disturbances, config.dt_control / config.plant_steps_per_control(), config.seed),
        reference(config.reference, engine::reference_start(config)),
        esc(config.plant.esc_rate_hz),
        params(config.plant),
        dt_control(config.dt_control) {
    engine::sort_schedule(config);
    if (o.observation == ObservationSource::estimated || o.action != ActionLevel::thrusts)
      nav.emplace(config);
    if (o.action == ActionLevel::position)
      controller = control::make_controller(config.controller, config.dt_control);
    if (o.action == ActionLevel::attitude) attitude.emplace(config.controller, config.dt_control);
    state = engine::initial_plant_state(config);
  }

  double t() const { return static_cast<double>(step) * dt_control; }

  // The measurement of control step `step`, taken once whoever asks first (the observation or
  // the controller), so an observed episode is the unobserved one.
  const control::Measurement& measurement() {
    if (meas_step != step) {
      nav->measure(step, state.head<sim::kRigidBodyStates>(), meas);
      meas_step = step;
    }
    return meas;
  }

  // The config's faults and mass/inertia variations, as the engine schedules them.
  void apply_scheduled(double time) {
    while (next_variation < config.variations.size() && config.variations[next_variation].t <= time) {
      const sim::Variation& v = config.variations[next_variation++];
      engine::apply_variation(config.plant, v, params);
    }
    while (next_fault < config.faults.size() && config.faults[next_fault].t <= time) {
      const sim::Fault& f = config.faults[next_fault++];
      lambda[f.rotor - 1] = f.effectiveness;
      if (f.known_to_allocator) allocator.set_known_effectiveness(f.rotor - 1, f.effectiveness);
    }
  }

  config::RunConfig config;
  sim::OctorotorPlant plant;
  sim::ThrustAllocator allocator;
  sim::Disturbances dist;
  sim::Reference reference;
  std::optional<engine::Navigation> nav;
  std::unique_ptr<control::Controller> controller;
  std::optional<AttitudeLoop> attitude;
  sim::Esc esc;
  sim::PlantParams params;
  sim::PlantState state;
  sim::Thrusts lambda = sim::Thrusts::Ones();
  sim::Thrusts to_rotors = sim::Thrusts::Zero();    // this control step's command
  sim::Thrusts last_thrust = sim::Thrusts::Zero();  // the previous environment step's
  std::array<double, sim::kRotors> action{};
  control::Measurement meas;
  long long meas_step = -1;
  long long step = 0;  // control steps flown
  double dt_control;
  std::size_t next_variation = 0, next_fault = 0;
};

Episode::Episode(const EnvSetup& setup) : setup_(&setup) {}
Episode::~Episode() = default;
Episode::Episode(Episode&&) noexcept = default;
Episode& Episode::operator=(Episode&&) noexcept = default;

const sim::PlantState& Episode::state() const {
  if (!v_) throw std::logic_error("the environment has not been reset: call reset() first");
  return v_->state;
}

double Episode::time() const {
  return v_ ? v_->t() : 0.0;
}

void Episode::reset(std::uint64_t seed, double* obs) {
  v_ = std::make_unique<Vehicle>(setup_->episode_config(seed), setup_->options());
  substeps_ = v_->config.plant_steps_per_control();
  dt_plant_ = v_->config.dt_control / substeps_;
  ended_ = false;
  reason_ = "";
  env_steps_ = 0;
  observe(obs);
}

void Episode::begin(const double* action) {
  const int n = setup_->action_size();
  const auto &lo = setup_->action_low(), &hi = setup_->action_high();
  for (int i = 0; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    v_->action[u] = std::isnan(action[i]) ? lo[u] : std::clamp(action[i], lo[u], hi[u]);
  }
}

void Episode::control() {
  Vehicle& v = *v_;
  const double t = v.t();
  v.apply_scheduled(t);
  v.dist.advance_to(t);
  // The sensors and the estimator run at every control step, as on the vehicle, whether or not
  // this step's action needs them: they integrate from one reading to the next.
  if (v.nav) (void)v.measurement();
  const double fmax = v.params.thrust_max;
  const auto& a = v.action;
  // Within the action space already (begin); the thrusts within this episode's own limit too.
  switch (setup_->options().action) {
    case ActionLevel::thrusts:
      for (int j = 0; j < sim::kRotors; ++j) v.to_rotors[j] = std::min(a[static_cast<std::size_t>(j)], fmax);
      break;
    case ActionLevel::attitude: {
      const control::Measurement& m = v.measurement();
      const auto u = v.attitude->compute(m, a[1], a[2], a[3]);
      const double u3 = std::min(a[0], sim::kRotors * fmax);
      const sim::AllocationResult r = v.allocator.allocate(sim::Vec4(u3, u[0], u[1], u[2]));
      v.attitude->adapt({r.achieved[1], r.achieved[2], r.achieved[3]},
                        {r.limited[1], r.limited[2], r.limited[3]});
      v.to_rotors = r.thrust;
      break;
    }
    case ActionLevel::position: {
      control::Reference ref;
      ref.x.pos = a[0];
      ref.y.pos = a[1];
      ref.z.pos = a[2];
      ref.psi.pos = a[3];
      const control::ControlOutput out = v.controller->compute(t, v.measurement(), ref);
      const sim::AllocationResult r = v.allocator.allocate(sim::Vec4(out.u[2], out.u[3], out.u[4], out.u[5]));
      v.controller->adapt(engine::allocation_feedback(r));
      v.to_rotors = r.thrust;
      break;
    }
  }
}

PlantStepItem Episode::substep_item(int substep) {
  Vehicle& v = *v_;
  const double ts = v.t() + substep * dt_plant_;
  v.dist.advance_to(ts);
  const sim::Thrusts& u = v.esc.holds() ? v.esc.update(ts, v.to_rotors) : v.to_rotors;
  return {&v.plant, &v.params, &v.dist, ts, u, v.lambda, &v.state};
}

void Episode::after_substep() {
  sim::PlantState& s = v_->state;
  if (engine::hold_on_ground(s) && setup_->options().termination.ground) return end("ground");
  if (!s.allFinite()) return end("non-finite state");
  for (int i : {sim::kX, sim::kY, sim::kZ})
    if (std::abs(s[i]) > engine::kBoundingBox) return end("left the bounding box");
}

void Episode::end_control() {
  ++v_->step;
}

void Episode::observe(double* obs) {
  Vehicle& v = *v_;
  const bool estimated = setup_->options().observation == ObservationSource::estimated;
  const double* x = estimated ? v.measurement().v.data() : v.state.data();
  for (int i = 0; i < sim::kRigidBodyStates; ++i) obs[i] = x[i];
  const sim::ReferenceSample ref = v.reference.at(v.t());
  obs[12] = x[sim::kX] - ref.pos[sim::kRefX];
  obs[13] = x[sim::kY] - ref.pos[sim::kRefY];
  obs[14] = x[sim::kZ] - ref.pos[sim::kRefZ];
  obs[15] = control::wrap_pi(x[sim::kPsi] - ref.pos[sim::kRefPsi]);
}

void Episode::finish(double* obs, double& reward, bool& terminated, bool& truncated) {
  Vehicle& v = *v_;
  ++env_steps_;
  const EnvOptions& o = setup_->options();
  const sim::PlantState& s = v.state;
  const sim::ReferenceSample ref = v.reference.at(v.t());
  const double ex = s[sim::kX] - ref.pos[sim::kRefX], ey = s[sim::kY] - ref.pos[sim::kRefY],
               ez = s[sim::kZ] - ref.pos[sim::kRefZ];
  const double evx = s[sim::kDx] - ref.vel[sim::kRefX], evy = s[sim::kDy] - ref.vel[sim::kRefY],
               evz = s[sim::kDz] - ref.vel[sim::kRefZ];
  const double epsi = control::wrap_pi(s[sim::kPsi] - ref.pos[sim::kRefPsi]);
  const double pos_sq = ex * ex + ey * ey + ez * ez;
  if (!ended_) {
    if (std::cos(s[sim::kPhi]) * std::cos(s[sim::kTheta]) < std::cos(o.termination.max_tilt))
      end("tilt");
    else if (pos_sq > o.termination.max_position_error * o.termination.max_position_error)
      end("position error");
  }
  const RewardWeights& w = o.reward;
  const double fmax = v.params.thrust_max;
  const sim::Thrusts frac = v.to_rotors / fmax;
  const sim::Thrusts change = (v.to_rotors - v.last_thrust) / fmax;
  v.last_thrust = v.to_rotors;
  reward = w.alive - w.position * pos_sq - w.velocity * (evx * evx + evy * evy + evz * evz) -
           w.attitude * (s[sim::kPhi] * s[sim::kPhi] + s[sim::kTheta] * s[sim::kTheta]) -
           w.yaw * epsi * epsi -
           w.rates * (s[sim::kDphi] * s[sim::kDphi] + s[sim::kDtheta] * s[sim::kDtheta] +
                      s[sim::kDpsi] * s[sim::kDpsi]) -
           w.effort * frac.squaredNorm() / sim::kRotors - w.change * change.squaredNorm() / sim::kRotors;
  terminated = ended_;
  if (terminated) reward -= w.terminated;
  truncated = !terminated && env_steps_ >= o.termination.max_episode_steps;
  if (truncated) end("truncated");
  observe(obs);
}

}  // namespace octosim::learning
