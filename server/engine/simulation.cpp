#include "engine/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "config/run_config_json.hpp"
#include "control/controller_factory.hpp"
#include "engine/allocation_feedback.hpp"
#include "engine/flight_schedule.hpp"
#include "engine/ground_contact.hpp"
#include "sim/coaxial_pair.hpp"
#include "sim/rotor_speed.hpp"

namespace octosim::engine {

namespace {

constexpr double kMaxTilt = 80.0 * std::numbers::pi / 180.0;  // [rad] (§8)
constexpr double kCrashSpeed = 2.0;                           // [m/s] (§3 ground)

std::array<std::optional<sim::StepInfo>, sim::kRefAxes> steps_of(const sim::Reference& r) {
  std::array<std::optional<sim::StepInfo>, sim::kRefAxes> out;
  for (int i = 0; i < sim::kRefAxes; ++i) out[i] = r.last_step(i);
  return out;
}

// A fault the allocator is told of, by the config, a live command or the fault detector: its
// effectiveness λ relative to the air's prior, which the allocator keeps apart (its columns scale
// by prior ⊙ λ, only λ reweights the partner). The detector estimates the whole effectiveness the
// allocator believes (it predicts with prior ⊙ λ): `believed` says so, and the prior is divided out.
void tell_allocator(sim::ThrustAllocator& allocator, int rotor_index, double effectiveness,
                    bool believed = false) {
  const double lambda =
      believed ? effectiveness / allocator.effectiveness_prior()[rotor_index] : effectiveness;
  allocator.set_known_effectiveness(rotor_index, lambda);
}

// The air's thrust factor of each rotor at equal commands within its pair (1 without the coaxial
// interference): the allocator's prior when it is told, the judge's truth always.
sim::Thrusts air_thrust_factors(const config::RunConfig& c) {
  sim::Thrusts k = sim::Thrusts::Ones();
  if (!c.plant.air.coaxial.enabled) return k;
  // The factors depend on the command ratio only: at equal commands they hold at any thrust.
  const sim::PairFactors f = sim::pair_factors({1.0, 1.0}, c.plant.air.pair());
  for (int j = 0; j < sim::kRotors; ++j) k[j] = sim::is_upper_rotor(j) ? f.thrust.upper : f.thrust.lower;
  return k;
}

// The flight controller's model of its coaxial pairs for the fault detector: the same closure the
// allocator's prior comes from (sim/coaxial_pair.hpp), at the pair's actual free-air thrusts.
class CoaxialAirModel final : public estimation::RotorAirModel {
 public:
  explicit CoaxialAirModel(const sim::CoaxialPairParams& pair) : pair_(pair) {}
  void pair_factors(double upper, double lower, double& upper_factor, double& lower_factor) const override {
    const sim::PairFactors f = sim::pair_factors({upper, lower}, pair_);
    upper_factor = f.thrust.upper;
    lower_factor = f.thrust.lower;
  }

 private:
  sim::CoaxialPairParams pair_;
};

// The judge's wrench capacity is the true plant's: the interference's thrust factors in A.
sim::Effectiveness judge_effectiveness(const config::RunConfig& c, const sim::OctorotorPlant& plant) {
  if (!c.plant.air.coaxial.enabled) return plant.effectiveness();
  return sim::air_effectiveness(plant.effectiveness(), air_thrust_factors(c));
}

// Event texts quote numbers as error messages do: the shortest text that reads back exactly.
std::string fmt(double x) {
  return config::shortest(x);
}

std::string gust_detail(const sim::Gust& g) {
  return "[" + fmt(g.accel[0]) + ", " + fmt(g.accel[1]) + ", " + fmt(g.accel[2]) + "] m/s^2 for " +
         fmt(g.duration) + " s";
}

}  // namespace

Simulation::Simulation(const config::RunConfig& config)
    : config_(config),
      plant_(config.plant),
      allocator_(plant_.effectiveness(), config.plant.thrust_max),
      disturbances_(config.disturbances, config.dt_control / config.plant_steps_per_control(), config.seed),
      reference_(config.reference, reference_start(config)),
      nav_(config),
      controller_(control::make_controller(config.controller, config.dt_control)),
      metrics_acc_(config.dt_control, steps_of(reference_)),
      params_(config.plant),
      dt_control_(config.dt_control),
      dt_plant_(config.dt_control / config.plant_steps_per_control()),
      substeps_(config.plant_steps_per_control()),
      total_steps_(config.control_steps()),
      esc_(config.plant.esc_rate_hz),
      capacity_(judge_effectiveness(config, plant_), sim::rotor_thrust_limit(config.plant)),
      judge_(config.dt_control),
      power_(config) {
  sort_schedule(config_);
  state_ = initial_plant_state(config);
  scheduled_gusts_ = config_.disturbances.gusts;
  sort_by_time(scheduled_gusts_);
  events_.reserve(config_.variations.size() + config_.faults.size() + scheduled_gusts_.size() + 256);
  if (config.plant.air.coaxial.enabled && config.plant.air.coaxial.allocator_prior)
    allocator_.set_effectiveness_prior(air_thrust_factors(config));
  hover_ = power_.hover_endurance(config.plant.mass);
  if (config.fdi.enabled) {
    if (!nav_.filter()) throw std::invalid_argument("fdi needs estimator ekf (validated at parse time)");
    const control::Prior& p = config.controller.prior;  // the controller's priors, never the plant's
    if (config.plant.air.coaxial.enabled && config.plant.air.coaxial.allocator_prior)
      fdi_air_ = std::make_unique<CoaxialAirModel>(config.plant.air.pair());
    fdi_.emplace(config.fdi, allocator_.nominal_effectiveness(), sim::Vec3(p.Ix, p.Iy, p.Iz), dt_control_,
                 fdi_air_.get());
  }
}

Simulation::~Simulation() = default;

void Simulation::apply_scheduled(double t) {
  while (next_variation_ < config_.variations.size() && config_.variations[next_variation_].t <= t) {
    const sim::Variation& v = config_.variations[next_variation_++];
    apply_variation(config_.plant, v, params_);
    events_.push_back({t, "variation", "mass x" + fmt(v.mass_scale) + ", inertia x" + fmt(v.inertia_scale)});
  }
  while (next_fault_ < config_.faults.size() && config_.faults[next_fault_].t <= t) {
    const sim::Fault& f = config_.faults[next_fault_++];
    lambda_[f.rotor - 1] = f.effectiveness;
    capacity_.set_lambda(lambda_);
    note_fault(t, f.effectiveness);
    if (f.known_to_allocator) tell_allocator(allocator_, f.rotor - 1, f.effectiveness);
    events_.push_back({t, "fault",
                       "rotor " + std::to_string(f.rotor) + " effectiveness " + fmt(f.effectiveness) +
                           (f.known_to_allocator ? " (allocator informed)" : " (allocator not informed)")});
  }
  // The config's gusts act through the disturbances already; the event says when each starts.
  while (next_gust_ < scheduled_gusts_.size() && scheduled_gusts_[next_gust_].t <= t)
    events_.push_back({t, "gust", gust_detail(scheduled_gusts_[next_gust_++]) + " (in the config)"});
}

const RunOutcome& Simulation::advance(long long max_steps, TelemetrySink* sink) {
  const long long end = std::min(total_steps_, step_ + max_steps);
  control::Measurement meas;
  control::Reference cref;
  while (outcome_.status == RunStatus::running && step_ < end) {
    const double t = static_cast<double>(step_) * dt_control_;
    apply_scheduled(t);
    disturbances_.advance_to(t);  // the row at t records the disturbance the plant starts from

    const sim::RigidState truth = state_.head<sim::kRigidBodyStates>();
    nav_.measure(step_, truth, meas);
    const sim::ReferenceSample ref = reference_.at(t);
    cref.x = {ref.pos[sim::kRefX], ref.vel[sim::kRefX], ref.acc[sim::kRefX]};
    cref.y = {ref.pos[sim::kRefY], ref.vel[sim::kRefY], ref.acc[sim::kRefY]};
    cref.z = {ref.pos[sim::kRefZ], ref.vel[sim::kRefZ], ref.acc[sim::kRefZ]};
    cref.psi = {ref.pos[sim::kRefPsi], ref.vel[sim::kRefPsi], ref.acc[sim::kRefPsi]};

    const control::ControlOutput out = controller_->compute(t, meas, cref);
    // On a battery the allocator may know the thrust limit its measured voltage leaves.
    const bool on_battery = power_.on_battery();
    const double alloc_limit = on_battery && config_.battery.allocator_knows_voltage
                                   ? power_.thrust_limit()
                                   : config_.plant.thrust_max;
    if (on_battery && config_.battery.allocator_knows_voltage) allocator_.set_thrust_max(alloc_limit);
    sim::AllocationResult alloc = allocator_.allocate(sim::Vec4(out.u[2], out.u[3], out.u[4], out.u[5]));
    if (config_.power.split == sim::SplitMode::min_power)
      alloc.thrust = power_.split(allocator_.nominal_effectiveness(), allocator_.known_effectiveness(),
                                  alloc.thrust, alloc_limit);
    controller_->adapt(allocation_feedback(alloc));
    last_ghat_ = out.g_hat;
    if (fdi_) detect_faults(t, alloc.thrust);

    if (on_battery)  // the judge knows the sag
      capacity_.set_thrust_max(std::min(power_.thrust_limit(), sim::rotor_thrust_limit(params_)));
    judge(t, ref, alloc);

    // What the rotors see: the allocator's command, or the ESC's held one between its ticks; on
    // a battery no more than the thrust its voltage leaves them.
    const sim::Thrusts& commanded = alloc.thrust;
    sim::Thrusts within_limit;
    if (on_battery) within_limit = commanded.cwiseMin(power_.thrust_limit());
    const sim::Thrusts& to_rotors = on_battery ? within_limit : commanded;
    const sim::Thrusts& seen = esc_.holds() ? esc_.update(t, to_rotors) : to_rotors;
    const sim::Thrusts applied = plant_.applied_thrust(state_, seen, lambda_, params_);
    const double power = power_.load(applied);
    if (step_ % config_.record_every == 0) record(t, applied, commanded, out, ref, sink);
    power_.discharge(dt_control_);
    if (on_battery) check_battery(t);

    sim::StepSample sample{t,
                           {truth[sim::kX], truth[sim::kY], truth[sim::kZ], truth[sim::kPsi],
                            truth[sim::kPhi], truth[sim::kTheta]},
                           {ref.pos[sim::kRefX], ref.pos[sim::kRefY], ref.pos[sim::kRefZ],
                            ref.pos[sim::kRefPsi], out.phi_d, out.theta_d},
                           std::cos(truth[sim::kPhi]) * std::cos(truth[sim::kTheta]),
                           &applied,
                           alloc.saturated,
                           &commanded,
                           params_.mass * params_.g / sim::kRotors,
                           power};
    metrics_acc_.add(sample);

    for (int i = 0; i < substeps_; ++i) {
      const double ts = t + i * dt_plant_;
      disturbances_.advance_to(ts);
      const sim::Thrusts& u = esc_.holds() ? esc_.update(ts, to_rotors) : to_rotors;
      state_ = plant_.step(ts, dt_plant_, state_, u, lambda_, params_, disturbances_);
      // The last substep ends on the control grid, as the server's step count reads it: the same
      // double whichever output reports the end.
      const double t_after =
          i + 1 == substeps_ ? static_cast<double>(step_ + 1) * dt_control_ : ts + dt_plant_;
      if (check_divergence(t_after)) break;
    }
    ++step_;
  }
  if (outcome_.status == RunStatus::running) {
    outcome_.t = time();
    if (step_ >= total_steps_) outcome_.status = RunStatus::completed;
  }
  judge_end();
  return outcome_;
}

bool Simulation::check_divergence(double t) {
  // Ground plane z = 0 (§3): contact holds the vehicle; a fast touchdown is a crash.
  if (state_[sim::kZ] < 0.0 && state_[sim::kDz] < -kCrashSpeed) {
    outcome_ = {RunStatus::diverged, t, "crashed: touched the ground at " + fmt(-state_[sim::kDz]) + " m/s"};
    return true;
  }
  hold_on_ground(state_);
  for (int i = 0; i < sim::kStates; ++i)
    if (!std::isfinite(state_[i])) {
      outcome_ = {RunStatus::diverged, t,
                  std::string("non-finite state (") +
                      (i < sim::kRigidBodyStates ? sim::kStateNames[i] : "rotor") + ")"};
      return true;
    }
  for (int i : {sim::kX, sim::kY, sim::kZ})
    if (std::abs(state_[i]) > kBoundingBox) {
      outcome_ = {
          RunStatus::diverged, t,
          std::string("left the bounding box: |") + sim::kStateNames[i] + "| > " + fmt(kBoundingBox) + " m"};
      return true;
    }
  // tilt = arccos(cos φ cos θ) > kMaxTilt, without the arccosine
  if (std::cos(state_[sim::kPhi]) * std::cos(state_[sim::kTheta]) < std::cos(kMaxTilt)) {
    outcome_ = {RunStatus::diverged, t, "tilt exceeded 80 deg"};
    return true;
  }
  return false;
}

void Simulation::record(double t, const sim::Thrusts& applied, const sim::Thrusts& commanded,
                        const control::ControlOutput& out, const sim::ReferenceSample& ref,
                        TelemetrySink* sink) {
  if (!sink) return;
  auto& v = row_.v;
  int k = 0;
  v[k++] = t;
  // x, y, z, dx, dy, dz, phi, theta, psi, dphi, dtheta, dpsi (the CSV order)
  for (int i : {sim::kX, sim::kY, sim::kZ, sim::kDx, sim::kDy, sim::kDz, sim::kPhi, sim::kTheta, sim::kPsi,
                sim::kDphi, sim::kDtheta, sim::kDpsi})
    v[k++] = state_[i];
  v[k++] = ref.pos[sim::kRefX];
  v[k++] = ref.pos[sim::kRefY];
  v[k++] = ref.pos[sim::kRefZ];
  v[k++] = ref.pos[sim::kRefPsi];
  v[k++] = out.phi_d;
  v[k++] = out.theta_d;
  for (double u : out.u) v[k++] = u;
  for (int j = 0; j < sim::kRotors; ++j) v[k++] = applied[j];
  const sim::DisturbanceSample d = disturbances_.at(t);
  const double wind_scale = d.wind_is_force ? 1.0 / params_.mass : 1.0;
  for (int i = 0; i < 3; ++i) v[k++] = d.wind[i] * wind_scale + d.gust[i];  // as the acceleration (47) adds
  for (int i = 0; i < 3; ++i) v[k++] = d.torque[i];
  v[k++] = params_.mass;
  v[k++] = params_.Ix;
  v[k++] = params_.Iy;
  v[k++] = params_.Iz;
  if (controller_->has_estimates()) {
    for (std::size_t a = 0; a < control::kAxes; ++a) {
      v[k++] = out.s[a];
      v[k++] = out.f_hat[a];
      v[k++] = out.g_hat[a];
    }
    for (std::size_t a = 0; a < control::kAxes; ++a) {  // then the intervals behind F̂ and ĝ
      v[k++] = out.f_yl[a];
      v[k++] = out.f_yr[a];
      v[k++] = out.g_yl[a];
      v[k++] = out.g_yr[a];
    }
  }
  if (nav_.estimating()) k += nav_.write_columns(&v[k]);
  for (int j = 0; j < sim::kRotors; ++j) v[k++] = commanded[j];  // last: the older columns keep their places
  if (power_.on_battery()) k += power_.write_columns(&v[k]);     // after them, a battery run's
  row_.size = k;
  sink->row(row_);
}

sim::Metrics Simulation::metrics() const {
  sim::Metrics m = metrics_acc_.finish();
  if (controller_->has_estimates())
    for (std::size_t a = 0; a < control::kAxes; ++a) m.ghat[a] = last_ghat_[a];
  m.estimation = nav_.metrics();
  if (fdi_) {
    m.fdi = fdi_metrics_;
    if (m.fdi->detected_rotor) m.fdi->lambda_hat = fdi_->lambda_hat()[*m.fdi->detected_rotor - 1];
  }
  m.verdict = judge_.finish(outcome_.status);
  if (const sim::Battery* b = power_.battery()) {
    m.battery = sim::BatteryMetrics{hover_->power,         hover_->time,         b->soc(),
                                    b->energy_delivered(), power_.min_voltage(), power_.max_current()};
  }
  return m;
}

void Simulation::note_fault(double t, double effectiveness) {
  if (effectiveness < 1.0 && !first_fault_t_) first_fault_t_ = t;
}

void Simulation::detect_faults(double t, const sim::Thrusts& commanded) {
  // The estimator's bias-corrected body rate as the Euler angle rates (47) is written in.
  const estimation::ErrorStateKf& kf = *nav_.filter();
  const sim::Vec3 rates =
      estimation::ErrorStateKf::euler_rates(estimation::ErrorStateKf::euler(kf.state().q), kf.rate());
  // With its model of the air the detector's λ̂ is the rotors' own; without, the allocator's
  // whole belief (its prior of the air, 1 without one, times λ̂).
  const bool air = static_cast<bool>(fdi_air_);
  const estimation::FdiDecision d = fdi_->step(
      rates, commanded, air ? allocator_.known_effectiveness() : allocator_.believed_effectiveness());
  if (d.kind == estimation::FdiDecision::Kind::none) return;
  tell_allocator(allocator_, d.rotor, d.lambda_hat, !air);
  auto estimate_event = [&](int rotor, double lambda_hat) {
    events_.push_back(
        {t, "fault_estimate",
         "rotor " + std::to_string(rotor + 1) + ": λ̂ = " + fmt(lambda_hat) + " at t = " + fmt(t) + " s"});
  };
  if (d.cleared >= 0) {  // an isolation moved to the partner: the first rotor is given back
    tell_allocator(allocator_, d.cleared, d.cleared_lambda, !air);
    estimate_event(d.cleared, d.cleared_lambda);
  }
  if (d.kind == estimation::FdiDecision::Kind::detected) {
    events_.push_back({t, "fault_detected",
                       "fault detected: rotor " + std::to_string(d.rotor + 1) + ", λ̂ = " + fmt(d.lambda_hat) +
                           " at t = " + fmt(t) + " s"});
    sim::FdiMetrics& m = fdi_metrics_;
    ++m.detections;
    if (lambda_[d.rotor] >= 1.0) ++m.false_alarms;  // the plant's truth, which the detector never sees
    if (!m.detected_rotor && lambda_[d.rotor] < 1.0) {
      m.detected_rotor = d.rotor + 1;
      m.detected_at = t;
      if (first_fault_t_) m.detection_delay = t - *first_fault_t_;
    }
  } else {
    estimate_event(d.rotor, d.lambda_hat);
  }
}

void Simulation::command_setpoint(const std::array<double, 4>& target, double blend) {
  reference_.move_to(time(), target, blend);
  events_.push_back({time(), "setpoint",
                     "x " + fmt(target[0]) + " m, y " + fmt(target[1]) + " m, z " + fmt(target[2]) +
                         " m, psi " + fmt(target[3]) + " rad over " + fmt(blend) + " s"});
}

void Simulation::command_gust(const std::array<double, 3>& accel, double duration) {
  const sim::Gust g{time(), duration, accel};
  disturbances_.add_gust(g);
  events_.push_back({time(), "gust", gust_detail(g)});
}

void Simulation::command_fault(int rotor, double effectiveness, bool known_to_allocator) {
  lambda_[rotor - 1] = effectiveness;
  capacity_.set_lambda(lambda_);
  note_fault(time(), effectiveness);
  if (known_to_allocator) tell_allocator(allocator_, rotor - 1, effectiveness);
  events_.push_back(
      {time(), "fault", "rotor " + std::to_string(rotor) + " effectiveness " + fmt(effectiveness)});
}

void Simulation::command_mass(double scale) {
  params_.mass = config_.plant.mass * scale;
  events_.push_back({time(), "mass", "mass x" + fmt(scale)});
}

}  // namespace octosim::engine

namespace octosim::engine {
void Simulation::check_battery(double t) {
  const sim::Battery& b = *power_.battery();
  const double capacity = lambda_.sum() * power_.thrust_limit();
  const double weight = params_.mass * params_.g;
  if (!battery_short_ && capacity < weight) {
    battery_short_ = true;
    events_.push_back({t, "battery",
                       "thrust capacity " + fmt(capacity) + " N below the weight " + fmt(weight) + " N at " +
                           fmt(power_.draw().voltage) + " V, state of charge " + fmt(b.soc())});
  }
  if (!battery_empty_ && b.soc() <= 0.0) {
    battery_empty_ = true;
    events_.push_back({t, "battery", "battery empty at " + fmt(power_.draw().voltage) + " V"});
  }
}

void Simulation::note_event(std::string kind, std::string detail) {
  events_.push_back({time(), std::move(kind), std::move(detail)});
}
}  // namespace octosim::engine
