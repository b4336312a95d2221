#pragma once
/// The one description of every run-config field: its JSON name, type, range, unit and
/// meaning. The JSON reader, the writer (normalised echo) and the reference documentation are
/// all visitors of this description, so a field cannot be read one way and shown another.
///
/// A visitor provides: number, optional_number, integer, boolean, string, enumeration,
/// numbers (a fixed-length array), object and list. See JsonReader and JsonWriter in
/// run_config_json.cpp, and SchemaWriter in json_schema.cpp (docs/config-reference.md is
/// rendered from its schema).

#include <array>
#include <limits>
#include <numbers>
#include <utility>

#include "config/run_config.hpp"
#include "sim/ground_effect.hpp"

namespace octosim::config {

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  // lo excluded
  bool hi_open = false;

  static Range any() { return {}; }
  static Range positive(double hi = std::numeric_limits<double>::infinity()) {
    return {0.0, hi, true, false};
  }
  static Range non_negative(double hi = std::numeric_limits<double>::infinity()) {
    return {0.0, hi, false, false};
  }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range symmetric(double m) { return {-m, m, false, false}; }
};

template <class E>
using EnumNames = std::initializer_list<std::pair<const char*, E>>;

inline constexpr double kMaxDuration = 3600.0;  // [s]
inline constexpr double kMaxPosition = 1000.0;  // [m], the bounding box of §8
inline constexpr std::size_t kMaxListItems = 64;

template <class V>
void describe_adaptive_axis(V& v, control::AdaptiveAxisConfig& a) {
  v.number("c", a.c, Range::positive(1e4), "1/s", "sliding surface slope, s = ė + c e (31)");
  v.number("eta", a.eta, Range::non_negative(1e6), "axis accel", "hitting gain η of (31)");
  v.number("beta", a.beta, Range::positive(1e6), "axis rate", "width β of the T1 hitting FLC (8)-(13)");
  v.numbers("gamma", a.gamma, Range::non_negative(1e9), "", "adaptation rates γ1..γ4 of (32)-(35)");
  v.numbers("range", a.range, Range::positive(1e6), "state, rate",
            "MF centres span [-r, r] for the state and for the rate (§5)");
  v.numbers("theta_g_bounds", a.theta_g_bounds, Range::positive(1e9), "",
            "projection set [g_min, g_max] of θ_g");
  v.number("theta_f_bound", a.theta_f_bound, Range::positive(1e9), "", "projection bound M_F on |θ_F|");
  v.number("theta_f_init", a.theta_f_init, Range::symmetric(1e9), "", "initial consequents of F̂");
  v.optional_number("theta_g_init", a.theta_g_init, Range::positive(1e9), "",
                    "initial consequents of ĝ; null: from the prior (g for x, y; 1/m; 1/I)");
}

template <class V>
void describe_controller(V& v, control::ControllerConfig& c) {
  using control::ControllerType;
  v.enumeration("type", c.type,
                EnumNames<ControllerType>{{"it2_adaptive", ControllerType::it2_adaptive},
                                          {"t1_adaptive", ControllerType::t1_adaptive},
                                          {"smc", ControllerType::smc},
                                          {"pid", ControllerType::pid}},
                "which controller flies");
  v.number("tilt_max", c.tilt_max, Range{0.0, 1.4, true, false}, "rad",
           "tilt limit before the inversion (§7)");
  v.object("command_filter", "second-order filter of φ_d, θ_d (§7)", [&](V& w) {
    w.number("wn", c.command_filter.wn, Range::positive(1e4), "rad/s", "natural frequency");
    w.number("zeta", c.command_filter.zeta, Range::positive(10), "", "damping ratio");
  });
  v.object("prior", "the controller's own nominal model (never the plant's true values)", [&](V& w) {
    w.number("mass", c.prior.mass, Range::positive(1e3), "kg", "nominal mass");
    w.number("Ix", c.prior.Ix, Range::positive(1e3), "kg m^2", "nominal roll inertia");
    w.number("Iy", c.prior.Iy, Range::positive(1e3), "kg m^2", "nominal pitch inertia");
    w.number("Iz", c.prior.Iz, Range::positive(1e3), "kg m^2", "nominal yaw inertia");
  });
  using control::Fou;
  v.enumeration("fou", c.adaptive.fou,
                EnumNames<Fou>{{"scaled", Fou::scaled},
                               {"uncertain_sigma", Fou::uncertain_sigma},
                               {"uncertain_mean", Fou::uncertain_mean}},
                "footprint of uncertainty of the IT2 MFs (§5)");
  v.number("fou_delta", c.adaptive.fou_delta, Range{0.0, 1.0, false, true}, "", "δ of the uncertain_* FOUs");
  using control::TypeReduction;
  v.enumeration("type_reduction", c.adaptive.type_reduction,
                EnumNames<TypeReduction>{{"fast", TypeReduction::fast}, {"km", TypeReduction::km}},
                "type reduction: the paper's Karnik-Mendel iteration or the faster exact method");
  v.boolean("cold_start", c.adaptive.cold_start, "θ_F = 0 and θ_g at its lower bound (§7)");
  for (std::size_t i = 0; i < control::kAxes; ++i)
    v.object(control::kAxisNames[i], "adaptive subsystem gains (§7)",
             [&](V& w) { describe_adaptive_axis(w, c.adaptive.axes[i]); });
  using control::Switching;
  v.enumeration("switching", c.smc.switching,
                EnumNames<Switching>{{"sat", Switching::sat}, {"sign", Switching::sign}},
                "smc switching function: sat(s/β) or sign(s) (chatters)");
  v.object("smc", "sliding-mode baseline gains (§9)", [&](V& w) {
    for (std::size_t i = 0; i < control::kAxes; ++i)
      w.object(control::kAxisNames[i], "", [&](V& a) {
        a.number("c", c.smc.axes[i].c, Range::positive(1e4), "1/s", "surface slope");
        a.number("k", c.smc.axes[i].k, Range::non_negative(1e6), "axis accel", "switching gain");
        a.number("beta", c.smc.axes[i].beta, Range::positive(1e6), "axis rate", "boundary layer of sat(s/β)");
      });
  });
  v.object(
      "stack", "the flight stack between the measured state and the law: filters, boundary layer (§11)",
      [&](V& w) {
        control::FlightStackConfig& f = c.stack;
        w.boolean("enabled", f.enabled,
                  "fly the stack; off: the law sees the measurement untouched (the paper's path)");
        w.number("gyro_cutoff", f.gyro_cutoff, Range::non_negative(1e4), "Hz",
                 "2nd-order Butterworth low-pass on the angular rates (PX4 IMU_GYRO_CUTOFF); 0: off");
        w.number("gyro_notch_freq", f.gyro_notch_freq, Range::non_negative(1e4), "Hz",
                 "notch centre on the angular rates (PX4 IMU_GYRO_NF0_FRQ); 0: off");
        w.number("gyro_notch_bandwidth", f.gyro_notch_bandwidth, Range::positive(1e4), "Hz",
                 "the notch's -3 dB width (PX4 IMU_GYRO_NF0_BW)");
        w.number(
            "dterm_cutoff", f.dterm_cutoff, Range::non_negative(1e4), "Hz",
            "second low-pass on the rates the law's derivative terms use (PX4 IMU_DGYRO_CUTOFF); 0: off");
        w.number("yaw_cutoff", f.yaw_cutoff, Range::non_negative(1e4), "Hz",
                 "a further low-pass on the yaw rate alone (Betaflight yaw_lowpass_hz); 0: off");
        w.number("velocity_cutoff", f.velocity_cutoff, Range::non_negative(1e4), "Hz",
                 "2nd-order Butterworth low-pass on the velocities; 0: off");
        w.number("disturbance_cutoff", f.disturbance_cutoff, Range::non_negative(1e4), "Hz",
                 "low-pass of the disturbance observer: the measured acceleration less what the thrust "
                 "and attitude explain, fed forward to the x, y and z laws; 0: off");
        w.number("disturbance_limit", f.disturbance_limit, Range::non_negative(1e3), "m/s^2",
                 "bound on each axis of the disturbance observer's estimate");
        w.numbers(
            "boundary_scale", f.boundary_scale, Range::positive(1e6), "x, y, z, φ, θ, ψ",
            "boundary layer Φ = scale × β of each axis's hitting term; smc's sign(s) flies as sat(s/Φ)");
      });
  v.object("pid", "cascaded PID baseline gains (§9)", [&](V& w) {
    for (std::size_t i = 0; i < control::kAxes; ++i)
      w.object(control::kAxisNames[i], "", [&](V& a) {
        a.number("kp", c.pid.axes[i].kp, Range::non_negative(1e6), "1/s^2", "proportional gain");
        a.number("ki", c.pid.axes[i].ki, Range::non_negative(1e6), "1/s^3", "integral gain");
        a.number("kd", c.pid.axes[i].kd, Range::non_negative(1e6), "1/s", "derivative gain");
        a.number("i_limit", c.pid.axes[i].i_limit, Range::non_negative(1e6), "axis accel",
                 "bound on the integral term (anti-windup)");
      });
  });
}

/// The air (sim/coaxial_pair.hpp, sim/rotor_drag.hpp, sim/ground_effect.hpp).
template <class V>
void describe_air(V& v, sim::AirParams& a) {
  v.number("rotor_radius", a.rotor_radius, Range::positive(10), "m", "rotor radius R (10-inch propellers)");
  v.number("air_density", a.air_density, Range::positive(10), "kg/m^3", "air density ρ (ISA sea level)");
  v.number("rotor_height", a.rotor_height, Range::symmetric(10), "m",
           "height of the upper rotors' disks above the vehicle's origin (the point resting on the ground)");
  v.object("coaxial", "each lower rotor in its upper rotor's wake (momentum theory)", [&](V& w) {
    w.boolean("enabled", a.coaxial.enabled, "the pair's thrusts from the interference model");
    w.number("spacing", a.coaxial.spacing, Range::non_negative(10), "m",
             "axial distance h between the disks of a pair; the lower disk is h below the upper");
    w.boolean("allocator_prior", a.coaxial.allocator_prior,
              "the allocator knows each rotor's thrust factor at equal commands (a prior), and the fault "
              "detector the pairs' interference it comes from");
  });
  v.object("drag", "rotor drag and induced drag, ∝ rotor speed × the hub's airspeed (RotorPy)", [&](V& w) {
    w.boolean("enabled", a.drag.enabled, "add the rotors' drag force and moment");
    w.number("rotor_drag", a.drag.rotor_drag, Range::non_negative(1.0), "N/((rad/s)(m/s))",
             "k_d, in the disk plane");
    w.number("induced_drag", a.drag.induced_drag, Range::non_negative(1.0), "N/((rad/s)(m/s))",
             "k_z, along the rotor axis");
  });
  v.object("ground_effect", "each rotor's thrust near the ground (Cheeseman-Bennett)", [&](V& w) {
    w.boolean("enabled", a.ground_effect.enabled, "T/T_free = 1/(1 - (R/4z)^2) at each rotor's height z");
    w.number("min_height_ratio", a.ground_effect.min_height_ratio,
             Range{sim::kGroundEffectSingularRatio, 10.0, true, false}, "",
             "z/R below which the factor is held (the formula is singular at z = R/4)");
  });
}

template <class V>
void describe_plant(V& v, sim::PlantParams& p) {
  v.number("mass", p.mass, Range::positive(1e3), "kg", "vehicle mass m");
  v.number("Ix", p.Ix, Range::positive(1e3), "kg m^2", "roll inertia");
  v.number("Iy", p.Iy, Range::positive(1e3), "kg m^2", "pitch inertia");
  v.number("Iz", p.Iz, Range::positive(1e3), "kg m^2", "yaw inertia");
  v.number("lift", p.lift, Range::positive(1.0), "N s^2", "lift coefficient K_p (b)");
  v.number("drag", p.drag, Range::positive(1.0), "N m s^2", "drag-torque coefficient K_d (d)");
  v.number("g", p.g, Range::non_negative(100), "m/s^2", "gravity");
  v.number("arm", p.arm, Range::positive(10), "m", "arm length l");
  v.number("K1", p.K1, Range::non_negative(100), "N/(m/s)", "translational drag, x");
  v.number("K2", p.K2, Range::non_negative(100), "N/(m/s)", "translational drag, y");
  v.number("K3", p.K3, Range::non_negative(100), "N/(m/s)", "translational drag, z");
  v.number("K4", p.K4, Range::non_negative(100), "N/(rad/s)", "rotational drag, roll");
  v.number("K5", p.K5, Range::non_negative(100), "N/(rad/s)", "rotational drag, pitch");
  v.number("K6", p.K6, Range::non_negative(100), "N/(rad/s)", "rotational drag, yaw");
  v.number("rotor_inertia", p.rotor_inertia, Range::non_negative(1.0), "kg m^2", "rotor inertia J_H");
  using sim::RotationalDrag;
  v.enumeration(
      "rotational_drag", p.rotational_drag,
      EnumNames<RotationalDrag>{{"paper", RotationalDrag::paper}, {"signed", RotationalDrag::signed_}},
      "a5 φ̇² as printed, or φ̇|φ̇| opposing motion (§3)");
  using sim::Gyroscopic;
  v.enumeration("gyroscopic", p.gyroscopic,
                EnumNames<Gyroscopic>{{"paper", Gyroscopic::paper}, {"physical", Gyroscopic::physical}},
                "signs of a6, a9 as printed, or derived from ω × H (§3)");
  v.number("thrust_max", p.thrust_max, Range::positive(1e3), "N", "per-rotor thrust limit");
  v.number("motor_tau", p.motor_tau, Range::non_negative(1.0), "s", "first-order motor lag (0: ideal)");
  // The rotor-speed model and the ESC (sim/rotor_speed.hpp, sim/esc.hpp): all off by default.
  using sim::RotorModel;
  v.enumeration("rotor_model", p.rotor_model,
                EnumNames<RotorModel>{{"thrust", RotorModel::thrust}, {"speed", RotorModel::speed}},
                "a rotor's state: its thrust (lagged by motor_tau), or its speed Ω with F = b Ω² (§3)");
  v.number("rotor_tau", p.rotor_tau, Range::non_negative(1.0), "s",
           "rotor_model speed: first-order lag of Ω (0: the speed follows the command at once)");
  v.number("omega_min", p.omega_min, Range::non_negative(1e5), "rad/s",
           "rotor_model speed: idle speed, the least speed commanded");
  v.number("omega_max", p.omega_max, Range::non_negative(1e5), "rad/s",
           "rotor_model speed: top speed, the most commanded (0: none)");
  v.number("omega_rate_max", p.omega_rate_max, Range::non_negative(1e7), "rad/s^2",
           "rotor_model speed: limit on |dΩ/dt| (0: none; needs rotor_tau > 0)");
  v.number("esc_rate_hz", p.esc_rate_hz, Range::non_negative(1e5), "Hz",
           "ESC update rate: the command reaches the rotors at its ticks and is held between them (0: "
           "every plant step)");
  v.object("aero", "the air: coaxial interference, rotor drag, ground effect (each off by default)",
           [&](V& w) { describe_air(w, p.air); });
}

template <class V>
void describe_state_map(V& v, std::array<double, sim::kRigidBodyStates>& a, Range r, const char* doc) {
  for (int i = 0; i < sim::kRigidBodyStates; ++i) v.number(sim::kStateNames[i], a[i], r, "SI", doc);
}

template <class V>
void describe_reference(V& v, sim::ReferenceConfig& r) {
  using sim::ReferenceType;
  v.enumeration("type", r.type,
                EnumNames<ReferenceType>{{"steps", ReferenceType::steps},
                                         {"hover", ReferenceType::hover},
                                         {"helix", ReferenceType::helix},
                                         {"figure8", ReferenceType::figure8},
                                         {"waypoints", ReferenceType::waypoints}},
                "shape of the reference trajectory");
  const Range pos = Range::symmetric(kMaxPosition);
  switch (r.type) {
    case ReferenceType::steps:
      v.list(
          "steps", r.steps, "quintic blends of one channel to a new value", [&](V& w, sim::ReferenceStep& s) {
            w.number("t", s.t, Range::closed(0, kMaxDuration), "s", "start of the blend");
            w.enumeration("axis", s.axis,
                          EnumNames<int>{
                              {"x", sim::kRefX}, {"y", sim::kRefY}, {"z", sim::kRefZ}, {"psi", sim::kRefPsi}},
                          "channel");
            w.number("to", s.to, pos, "m or rad", "value reached");
            w.number("duration", s.duration, Range::positive(kMaxDuration), "s", "length of the blend");
          });
      break;
    case ReferenceType::hover:
      v.numbers("target", r.target, pos, "m, m, m, rad", "x, y, z, ψ to hold");
      v.number("t_start", r.t_start, Range::closed(0, kMaxDuration), "s", "when the climb starts");
      v.number("climb", r.climb, Range::positive(kMaxDuration), "s", "length of the climb blend");
      break;
    case ReferenceType::helix:
    case ReferenceType::figure8:
      v.number("radius", r.radius, Range::non_negative(kMaxPosition), "m",
               "helix radius / figure-8 x amplitude");
      if (r.type == ReferenceType::figure8)
        v.number("width", r.width, Range::non_negative(kMaxPosition), "m", "figure-8 y amplitude");
      v.number("omega", r.omega, Range::non_negative(100), "rad/s", "angular rate along the path");
      v.number("altitude", r.altitude, Range::closed(0, kMaxPosition), "m", "height of the path");
      if (r.type == ReferenceType::helix)
        v.number("climb_rate", r.climb_rate, Range::symmetric(100), "m/s", "vertical speed");
      v.number("ramp", r.ramp, Range::positive(kMaxDuration), "s", "fade-in of the path");
      break;
    case ReferenceType::waypoints:
      v.list("waypoints", r.waypoints, "rest-to-rest quintic segments", [&](V& w, sim::Waypoint& p) {
        w.number("t", p.t, Range{0.0, kMaxDuration, true, false}, "s", "arrival time");
        w.number("x", p.pos[sim::kRefX], pos, "m", "");
        w.number("y", p.pos[sim::kRefY], pos, "m", "");
        w.number("z", p.pos[sim::kRefZ], pos, "m", "");
        w.number("psi", p.pos[sim::kRefPsi], pos, "rad", "");
      });
      break;
  }
}

template <class V>
void describe_dryden(V& v, sim::DrydenConfig& d) {
  using sim::TurbulenceIntensity;
  v.enumeration("intensity", d.intensity,
                EnumNames<TurbulenceIntensity>{{"light", TurbulenceIntensity::light},
                                               {"moderate", TurbulenceIntensity::moderate},
                                               {"severe", TurbulenceIntensity::severe}},
                "MIL-F-8785C level: W20 = 15, 30 or 45 kn (7.72, 15.43, 23.15 m/s)");
  v.optional_number("w20", d.w20, Range::non_negative(50), "m/s",
                    "wind speed at 20 ft; null: from intensity (a number overrides it)");
  v.number("altitude", d.altitude, Range::closed(sim::kDrydenMinAltitude, sim::kDrydenMaxAltitude), "m",
           "altitude h of the scale lengths and intensities (the low-altitude model: 10 to 1000 ft)");
  v.number("direction", d.direction, Range::symmetric(2.0 * std::numbers::pi), "rad",
           "heading the mean wind blows towards, from +x towards +y (u along it)");
  v.number("drag", d.drag, Range::non_negative(100), "kg/s",
           "translational drag c_d: the force is c_d × the air's velocity, W = F/m");
  v.boolean("mean_wind", d.mean_wind,
            "also blow the mean wind U(h) = W20 ln(h/z0)/ln(20 ft/z0) along direction");
}

template <class V>
void describe_disturbances(V& v, sim::DisturbanceConfig& d) {
  using sim::WindModel;
  v.enumeration("wind", d.wind,
                EnumNames<WindModel>{{"none", WindModel::none},
                                     {"paper", WindModel::paper},
                                     {"constant", WindModel::constant},
                                     {"dryden", WindModel::dryden}},
                "wind W1..W3: none, the paper's (88), constant, or Dryden turbulence through drag");
  using sim::TorqueModel;
  v.enumeration("torque", d.torque,
                EnumNames<TorqueModel>{{"none", TorqueModel::none}, {"paper", TorqueModel::paper}},
                "torque disturbances d1..d3: none or torque_ratio × wind_scale × (88)");
  using sim::WindAs;
  v.enumeration(
      "wind_as", d.wind_as,
      EnumNames<WindAs>{{"acceleration", WindAs::acceleration}, {"force", WindAs::force}},
      "W of paper and constant enters as an acceleration (47) or as a force (W/m); dryden is a force");
  v.numbers("wind_accel", d.wind_accel, Range::symmetric(100), "m/s^2", "constant wind vector");
  v.number("wind_start", d.wind_start, Range::closed(0, kMaxDuration), "s", "constant wind starts");
  v.number("wind_scale", d.wind_scale, Range::non_negative(100), "×",
           "multiplies W of every wind model (and the paper torque, which follows (88))");
  v.number("torque_ratio", d.torque_ratio, Range::symmetric(100), "", "d_i = ratio × W_i");
  v.object("dryden", "Dryden turbulence (MIL-F-8785C low altitude), for wind = dryden",
           [&](V& w) { describe_dryden(w, d.dryden); });
  v.list("gusts", d.gusts, "windows of extra acceleration", [&](V& w, sim::Gust& g) {
    w.number("t", g.t, Range::closed(0, kMaxDuration), "s", "start");
    w.number("duration", g.duration, Range::positive(kMaxDuration), "s", "length");
    w.numbers("accel", g.accel, Range::symmetric(100), "m/s^2", "acceleration added to ẍ, ÿ, z̈");
  });
}

/// The realistic sensor suites (sim/sensors/suite_config.hpp, where the datasheet defaults are).
template <class V>
void describe_sensor_suite(V& v, sim::SensorConfig& s) {
  using sim::SensorSuiteModel;
  v.enumeration("model", s.model,
                EnumNames<SensorSuiteModel>{{"ideal", SensorSuiteModel::ideal},
                                            {"imu_gnss", SensorSuiteModel::imu_gnss},
                                            {"imu_mocap", SensorSuiteModel::imu_mocap}},
                "ideal: the state with noise_std, bias, delay; imu_gnss / imu_mocap: an IMU at the control "
                "rate, GNSS or motion-capture position, barometer and magnetometer (needs estimator ekf)");
  using sim::GnssGrade;
  v.enumeration("gnss_grade", s.gnss_grade,
                EnumNames<GnssGrade>{{"rtk", GnssGrade::rtk}, {"standard", GnssGrade::standard}},
                "the GNSS noise figures: RTK (centimetre, u-blox ZED-F9P) or standard (metre)");
  const Range noise = Range::non_negative(1e3);
  v.object("imu", "gyroscope and accelerometer, every control step (Bosch BMI088)", [&](V& w) {
    w.number("gyro_noise_density", s.imu.gyro_noise_density, noise, "rad/s/sqrt(Hz)", "gyro white noise");
    w.number("gyro_bias_walk", s.imu.gyro_bias_walk, noise, "rad/s/sqrt(s)", "gyro bias random walk");
    w.number("gyro_turn_on_bias", s.imu.gyro_turn_on_bias, noise, "rad/s", "σ of the gyro bias at turn-on");
    w.number("gyro_range", s.imu.gyro_range, Range::positive(1e3), "rad/s", "gyro saturation");
    w.number("accel_noise_density", s.imu.accel_noise_density, noise, "m/s^2/sqrt(Hz)",
             "accelerometer white noise");
    w.number("accel_bias_walk", s.imu.accel_bias_walk, noise, "m/s^2/sqrt(s)",
             "accelerometer bias random walk");
    w.number("accel_turn_on_bias", s.imu.accel_turn_on_bias, noise, "m/s^2",
             "σ of the accelerometer bias at turn-on");
    w.number("accel_range", s.imu.accel_range, Range::positive(1e4), "m/s^2", "accelerometer saturation");
  });
  v.object("gnss", "GNSS position and velocity, for imu_gnss (u-blox ZED-F9P)", [&](V& w) {
    w.number("rate", s.gnss.rate, Range::closed(0.01, 1e3), "Hz",
             "fix rate; 1/rate a multiple of dt_control");
    w.number("latency", s.gnss.latency, Range::closed(0, 1.0), "s", "age of a fix when it arrives");
    w.optional_number("horizontal_std", s.gnss.horizontal_std, noise, "m",
                      "σ of x and y; null: the grade's (RTK 0.0085, standard 1.27)");
    w.optional_number("vertical_std", s.gnss.vertical_std, noise, "m",
                      "σ of z; null: the grade's (RTK 0.0148, standard 2.5)");
    w.optional_number("velocity_std", s.gnss.velocity_std, noise, "m/s", "σ per axis; null: 0.05");
  });
  v.object("mocap", "motion-capture position, for imu_mocap (OptiTrack / Vicon)", [&](V& w) {
    w.number("rate", s.mocap.rate, Range::closed(0.01, 1e3), "Hz",
             "frame rate; 1/rate a multiple of dt_control");
    w.number("latency", s.mocap.latency, Range::closed(0, 1.0), "s", "age of a frame when it arrives");
    w.number("position_std", s.mocap.position_std, noise, "m", "σ per axis");
  });
  v.object("baro", "barometric height (Bosch BMP388)", [&](V& w) {
    w.boolean("enabled", s.baro.enabled, "fly with a barometer");
    w.number("rate", s.baro.rate, Range::closed(0.01, 1e3), "Hz", "1/rate a multiple of dt_control");
    w.number("noise_std", s.baro.noise_std, noise, "m", "white noise");
    w.number("drift", s.baro.drift, noise, "m/sqrt(s)", "random walk of the offset");
  });
  v.object("mag", "magnetic heading (Bosch BMM150)", [&](V& w) {
    w.boolean("enabled", s.mag.enabled, "fly with a magnetometer (the ekf needs it)");
    w.number("rate", s.mag.rate, Range::closed(0.01, 1e3), "Hz", "1/rate a multiple of dt_control");
    w.number("heading_std", s.mag.heading_std, noise, "rad", "σ of the heading");
  });
}

template <class V>
void describe_power(V& v, sim::PowerConfig& p) {
  v.number("figure_of_merit", p.rotor.figure_of_merit, Range{0.0, 1.0, true, false}, "",
           "FM: ideal induced power over the rotor's shaft power, P = κ T^1.5 / (FM √(2ρA))");
  v.number("drive_efficiency", p.rotor.drive_efficiency, Range{0.0, 1.0, true, false}, "",
           "η of motor and ESC together: the battery supplies P / η");
  v.enumeration("split", p.split,
                EnumNames<sim::SplitMode>{{"allocator", sim::SplitMode::allocator},
                                          {"min_power", sim::SplitMode::min_power}},
                "allocator: the thrusts as the allocator gives them; min_power: moved within its null "
                "space (the upper/lower split of each coaxial pair) to the least power, same u3..u6");
}

template <class V>
void describe_battery(V& v, sim::BatteryConfig& b) {
  v.boolean("enabled", b.enabled,
            "fly on the battery: its voltage sag lowers the rotors' thrust limit, its state of charge falls");
  v.integer("cells", b.cells, 1, 24, "cells in series (4: a 4S pack)");
  v.number("capacity", b.capacity, Range::positive(1000), "Ah", "charge of a full pack");
  v.number("cell_resistance", b.cell_resistance, Range::non_negative(10), "ohm",
           "internal resistance of one cell; the pack's is cells × this");
  v.number("initial_soc", b.initial_soc, Range{0.0, 1.0, true, false}, "", "state of charge at t = 0");
  v.boolean("allocator_knows_voltage", b.allocator_knows_voltage,
            "the allocator's thrust limit follows the measured voltage (a flight controller's battery "
            "compensation); false: it keeps plant.thrust_max and the rotors saturate unannounced");
}

template <class V>
void describe_run(V& v, RunConfig& c) {
  v.string("name", c.name, 200, "a label for people");
  v.number("duration", c.duration, Range::positive(kMaxDuration), "s", "simulated time");
  v.number("dt_plant", c.dt_plant, Range::closed(1e-5, 0.01), "s", "RK4 step");
  v.number("dt_control", c.dt_control, Range::closed(1e-5, 0.1), "s",
           "control period, a multiple of dt_plant");
  v.integer("seed", c.seed, 0, 9007199254740991.0, "seed of every random element");
  v.object("initial_state", "where the vehicle starts (on the ground at rest by default)", [&](V& w) {
    // z is height above the ground plane z = 0: a start below it is not a place to be.
    for (int i = 0; i < sim::kRigidBodyStates; ++i)
      w.number(sim::kStateNames[i], c.initial_state.v[i],
               i == sim::kZ ? Range::closed(0, kMaxPosition) : Range::symmetric(kMaxPosition), "SI",
               "initial value");
  });
  v.object("controller", "the controller and its gains", [&](V& w) { describe_controller(w, c.controller); });
  v.object("plant", "the true plant (§3, Table 2)", [&](V& w) { describe_plant(w, c.plant); });
  v.object("sensors", "what the controller measures", [&](V& w) {
    w.object("noise_std", "Gaussian noise per state",
             [&](V& m) { describe_state_map(m, c.sensors.noise_std, Range::non_negative(100), "std"); });
    w.object("bias", "bias per state",
             [&](V& m) { describe_state_map(m, c.sensors.bias, Range::symmetric(100), "bias"); });
    w.number("delay", c.sensors.delay, Range::closed(0, 1.0), "s", "measurement delay");
    describe_sensor_suite(w, c.sensors);
  });
  v.object("estimator", "the state estimator the controller flies on", [&](V& w) {
    using estimation::EstimatorType;
    w.enumeration("type", c.estimator.type,
                  EnumNames<EstimatorType>{{"none", EstimatorType::none}, {"ekf", EstimatorType::ekf}},
                  "none: the sensors' state as it is (ideal sensors); ekf: an error-state EKF on the "
                  "imu_gnss or imu_mocap sensors");
    w.object("output",
             "the output predictor: lets the EKF's corrections through to the controller as first-order "
             "responses instead of steps (PX4 EKF2_TAU_POS / EKF2_TAU_VEL); 0: as steps",
             [&](V& o) {
               o.number("position", c.estimator.output.position, Range::closed(0, 10), "s",
                        "time constant of the position corrections");
               o.number("velocity", c.estimator.output.velocity, Range::closed(0, 10), "s",
                        "time constant of the velocity corrections");
               o.number("attitude", c.estimator.output.attitude, Range::closed(0, 10), "s",
                        "time constant of the attitude corrections");
             });
  });
  v.object("fdi", "fault detection and isolation: the allocator learns of a lost rotor by itself", [&](V& w) {
    w.boolean("enabled", c.fdi.enabled, "detect and isolate rotor losses (needs estimator ekf)");
    w.number("threshold", c.fdi.threshold, Range::positive(1e4), "rad/s^2",
             "detection threshold on the unexplained angular acceleration |e|");
    w.number("bandwidth", c.fdi.bandwidth, Range::positive(1e4), "rad/s",
             "of each of the residual's two first-order filters; bandwidth × dt_control < 1");
    w.number("persistence", c.fdi.persistence, Range::closed(0, 10), "s",
             "|e| above the threshold this long before isolating");
    w.number("min_explained", c.fdi.min_explained, Range{0.0, 1.0, true, false}, "",
             "share of |e|² the isolated rotor's signature must explain");
    w.number("inertia_time", c.fdi.inertia_time, Range::positive(1e4), "s",
             "memory of the estimate of how much of the predicted angular acceleration is missing "
             "(an inertia the prior does not know)");
    w.number("refine_after", c.fdi.refine_after, Range::closed(0, 10), "s",
             "from an isolation to the refinement of its λ̂ (0: never)");
    w.number("motor_tau_prior", c.fdi.motor_tau_prior, Range::closed(0, 10), "s",
             "the motors' time constant the detector assumes: the commanded thrusts pass through this "
             "first-order lag before predicting (0: no lag; a prior, not plant.motor_tau)");
  });
  v.object("reference", "the trajectory to track", [&](V& w) { describe_reference(w, c.reference); });
  v.object("disturbances", "wind, torque and gusts", [&](V& w) { describe_disturbances(w, c.disturbances); });
  v.list("variations", c.variations, "plant changes the controller is not told of",
         [&](V& w, sim::Variation& x) {
           w.number("t", x.t, Range::closed(0, kMaxDuration), "s", "from this time");
           w.number("mass_scale", x.mass_scale, Range::positive(100), "×", "mass × nominal");
           w.number("inertia_scale", x.inertia_scale, Range::positive(100), "×", "inertias × nominal");
         });
  v.list("faults", c.faults, "rotor effectiveness losses", [&](V& w, sim::Fault& f) {
    w.number("t", f.t, Range::closed(0, kMaxDuration), "s", "from this time");
    w.integer("rotor", f.rotor, 1, 8, "rotor 1..8");
    w.number("effectiveness", f.effectiveness, Range::closed(0, 1), "", "λ: 0 lost, 1 healthy");
    w.boolean("known_to_allocator", f.known_to_allocator, "the allocator excludes the rotor");
  });
  v.object("power", "what the rotors' thrust costs in power (docs/model.md \"Power and the battery\")",
           [&](V& w) { describe_power(w, c.power); });
  v.object("battery", "a battery pack of series cells supplying that power; off: an endless supply",
           [&](V& w) { describe_battery(w, c.battery); });
  v.number(
      "pace", c.pace, Range::closed(0, 1000), "× real time",
      "a served run's speed (0: as fast as possible); the CLI and sweeps always fly as fast as possible");
  v.integer("record_every", c.record_every, 1, 1e6, "keep one telemetry row every N control steps");
  v.number("stream_hz", c.stream_hz, Range{0.0, 240.0, true, false}, "Hz", "WebSocket frame rate");
}

}  // namespace octosim::config
