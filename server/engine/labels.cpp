#include "engine/labels.hpp"

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "config/field_labels.hpp"
#include "engine/run_report.hpp"

namespace octosim::engine {

using nlohmann::json;

namespace {

constexpr std::array<const char*, 6> kAxes = {"x", "y", "z", "phi", "theta", "psi"};
constexpr std::array<const char*, 6> kAxisSymbols = {"x", "y", "z", "φ", "θ", "ψ"};

struct Family {
  const char* name;
  const char* label;
  std::array<const char*, 6> units;  // per axis (x y z φ θ ψ); a scalar's in [0]
  bool per_axis;
  const char* meaning;
};

// ĝ estimates the input gain g of ẍ = F + g u: for x, y the acceleration per unit tilt input
// (u1, u2 are plain numbers), for z per newton of thrust, for the angles per newton metre.
constexpr Family kFamilies[] = {
    {"rmse",
     "RMSE",
     {"m", "m", "m", "rad", "rad", "rad"},
     true,
     "√(Σ e² / N), N the number of control steps"},
    {"iae", "IAE", {"m·s", "m·s", "m·s", "rad·s", "rad·s", "rad·s"}, true, "Σ |e| dt"},
    {"ise", "ISE", {"m²·s", "m²·s", "m²·s", "rad²·s", "rad²·s", "rad²·s"}, true, "Σ e² dt"},
    {"itae", "ITAE", {"m·s²", "m·s²", "m·s²", "rad·s²", "rad·s²", "rad·s²"}, true, "Σ t |e| dt"},
    {"max_abs_error",
     "max |e|",
     {"m", "m", "m", "rad", "rad", "rad"},
     true,
     "max |e| over t ≥ 5 s (the take-off transient left out); null when the run ends before 5 s"},
    {"settling_time",
     "settling time",
     {"s", "s", "s", "s", "s", "s"},
     true,
     "for an axis with a step reference: time from the start of the last step until the response last left "
     "the 2 % band around the final value; `null` if it is still outside at the end or there is no step"},
    {"overshoot",
     "overshoot",
     {"1", "1", "1", "1", "1", "1"},
     true,
     "the largest excursion past the final value in the step's direction, as a fraction of the step's size"},
    {"ghat",
     "final ĝ",
     {"m/s²", "m/s²", "1/kg", "1/(kg m²)", "1/(kg m²)", "1/(kg m²)"},
     true,
     "the final ĝ per subsystem (adaptive controllers): the estimated input gain g of ẍ = F + g u, i.e. the "
     "acceleration per unit of the subsystem's input (tilt u1, u2; thrust u3 [N]; moments u4..u6 [N m])"},
    {"max_tilt", "max tilt", {"rad"}, false, "max acos(cos φ cos θ)"},
    {"min_thrust",
     "min thrust",
     {"N"},
     false,
     "the smallest of F1..F8 over t ≥ 1 s; null when the run ends before 1 s"},
    {"max_thrust",
     "max thrust",
     {"N"},
     false,
     "the largest of F1..F8 over t ≥ 1 s; null when the run ends before 1 s"},
    {"chattering",
     "chattering",
     {"N"},
     false,
     "the mean |F_j(k) − F_j(k−1)| over rotors and control steps, of the applied thrusts (the same value "
     "as `chattering_applied`)"},
    {"chattering_commanded",
     "commanded chattering",
     {"N"},
     false,
     "the mean |F_c,j(k) − F_c,j(k−1)| over rotors and control steps of the allocator's commanded thrusts "
     "(F_cmd1..F_cmd8): where the chattering starts, before the motors smooth it"},
    {"chattering_applied",
     "applied chattering",
     {"N"},
     false,
     "the mean |F_j(k) − F_j(k−1)| over rotors and control steps of the applied thrusts (F1..F8): what "
     "reaches the air, after motor lag, speed limits and faults"},
    {"thrust_mean",
     "mean total thrust",
     {"N"},
     false,
     "the mean over control steps of Σ F_j (applied): the control effort of lift (m g when hovering)"},
    {"thrust_rms_from_hover",
     "thrust RMS from hover",
     {"N"},
     false,
     "√(mean over control steps and rotors of (F_j − m g / 8)²), F applied and m the mass in force: how far "
     "the rotors work from an even hover"},
    {"saturation_fraction",
     "saturation",
     {"1"},
     false,
     "the fraction of control steps in which the allocator held a rotor at a thrust limit"},
    {"effort", "effort", {"N²·s"}, false, "∫ Σ F_j² dt"},
    {"energy",
     "energy",
     {"J"},
     false,
     "∫ Σ_j P_j dt, P_j = κ_j F_j^{3/2} / (FM √(2ρA) η) the electrical power of rotor j at its applied "
     "thrust (momentum theory with a figure of merit; power.*)"},
    {"steps", "control steps", {""}, false, "control steps flown"},
    {"wall_time_s",
     "wall time",
     {"s"},
     false,
     "wall-clock seconds from the flight's start (a server run: when it got a worker) to its end, pacing "
     "sleeps and pauses included; `timings.wall_s` of `GET /api/runs/{id}` is the same value"},
    {"compute_time_s",
     "compute time",
     {"s"},
     false,
     "wall-clock seconds spent stepping the flight (a headless run: all of `wall_time_s` but building the "
     "flight; a paced run: a small part of it)"},
    {"cpu_time_s",
     "CPU time",
     {"s"},
     false,
     "CPU seconds the threads stepping the flight consumed while stepping it"},
    {"realtime_factor",
     "realtime factor",
     {"×"},
     false,
     "simulated time ÷ `wall_time_s` (a paced run: about its `pace`)"},
    {"estimation/position_rmse",
     "estimate RMSE",
     {"m", "m", "m"},
     true,
     "the estimator's position error √(mean δp²) per axis (runs with an estimator)"},
    {"estimation/position_rmse_3d", "estimate RMSE position", {"m"}, false, "√(mean |δp|²) of the estimate"},
    {"estimation/position_max_error",
     "estimate max position error",
     {"m"},
     false,
     "max |δp| of the estimate"},
    {"estimation/velocity_rmse_3d",
     "estimate RMSE velocity",
     {"m/s"},
     false,
     "√(mean |δv|²) of the estimate"},
    {"estimation/attitude_rmse",
     "estimate RMSE attitude",
     {"rad"},
     false,
     "√(mean angle(q̂⁻¹ q)²) of the estimated attitude"},
    {"estimation/attitude_max_error",
     "estimate max attitude error",
     {"rad"},
     false,
     "max angle(q̂⁻¹ q) of the estimated attitude"},
    {"estimation/nees_mean",
     "NEES mean",
     {""},
     false,
     "mean normalised estimation error squared δxᵀ P⁻¹ δx of the 15 error states, sampled once a second; a "
     "consistent filter's lies within its bounds"},
    {"estimation/nees_mean_bounds",
     "NEES mean bound",
     {""},
     false,
     "the 95 % interval [low, high] of χ²(15 N) / N for N samples, where a consistent filter's NEES mean "
     "lies"},
    {"estimation/nees_in_bounds",
     "NEES samples in bounds",
     {"1"},
     false,
     "the fraction of the NEES samples within the χ²(15) 95 % interval [6.26, 27.49] (about 95 % if "
     "consistent)"},
    {"estimation/nees_samples", "NEES samples", {""}, false, "how many NEES samples were taken"},
    {"fdi/detected_rotor",
     "detected rotor",
     {""},
     false,
     "the first rotor fault detection isolated while it was faulty (1-based); `null` if none (runs with "
     "fdi)"},
    {"fdi/detected_at", "detected at", {"s"}, false, "when that isolation came"},
    {"fdi/detection_delay", "detection delay", {"s"}, false, "how long after the first rotor fault it came"},
    {"fdi/lambda_hat",
     "λ̂",
     {""},
     false,
     "the detector's last estimate of that rotor's effectiveness (1 healthy, 0 lost)"},
    {"fdi/detections", "detections", {""}, false, "isolations made (refinements not counted)"},
    {"fdi/false_alarms", "false alarms", {""}, false, "isolations that named a rotor healthy then"},
    // Runs on a battery (battery.enabled).
    {"battery/hover_power",
     "hover power",
     {"W"},
     false,
     "electrical power of a steady hover at plant.mass: thrusts m g / 8 (or their power.split), on a "
     "battery"},
    {"battery/hover_endurance",
     "hover endurance",
     {"s"},
     false,
     "how long that hover lasts on the run's battery from battery.initial_soc: until the thrust limit at "
     "the sagging voltage falls below the hover thrust or the pack is empty"},
    {"battery/soc_end", "final state of charge", {"1"}, false, "the battery's state of charge at the end"},
    {"battery/energy_delivered",
     "energy delivered",
     {"J"},
     false,
     "∫ V I dt the battery delivered (the energy metric's, at the control steps)"},
    {"battery/min_voltage", "min voltage", {"V"}, false, "the lowest terminal voltage under load"},
    {"battery/max_current", "max current", {"A"}, false, "the highest current drawn"},
    // The judge's verdict (sim/flight_verdict.hpp), from the true plant.
    {"verdict/cause",
     "cause",
     {""},
     false,
     "why a diverged or grounded flight was lost: infeasible, saturated, grounded or unstable (a word; "
     "`null` for a completed flight)"},
    {"verdict/infeasible_at",
     "infeasible at",
     {"s"},
     false,
     "the first control step at which the working rotors could not give the wrench that holds the "
     "reference (true plant); `null` if never"},
    {"verdict/margin_at_infeasible",
     "margin when infeasible",
     {"N"},
     false,
     "the thrust margin (α* − 1) × needed thrust then, negative"},
    {"verdict/capacity_at_infeasible",
     "capacity when infeasible",
     {"1"},
     false,
     "α* then: the rotors give at most α* × the needed wrench"},
    {"verdict/min_margin", "min thrust margin", {"N"}, false, "the smallest thrust margin over the flight"},
    {"verdict/min_margin_at", "min margin at", {"s"}, false, "when the smallest thrust margin came"},
    {"verdict/longest_saturation",
     "longest saturation",
     {"s"},
     false,
     "the longest unbroken run of control steps with a rotor at a limit and the demand not met (the "
     "allocator "
     "could not deliver one of u3..u6)"},
    {"verdict/saturated_at",
     "saturated at",
     {"s"},
     false,
     "when such a run first lasted `saturated_for`; `null` if never"},
    {"verdict/saturated_for",
     "saturation that loses a flight",
     {"s"},
     false,
     "how long a rotor must sit at a limit with the demand not met, without a break, for the cause "
     "`saturated`"},
};

std::string units_text(const Family& f) {
  if (!f.per_axis) return f.units[0];
  if (f.units[3] == nullptr) return f.units[0];  // estimation position: x, y, z
  bool same = true;
  for (const char* u : f.units) same = same && std::string(u) == f.units[0];
  if (same) return f.units[0];
  std::string out;
  // Axes sharing a unit are listed together: "m (x, y, z), rad (φ, θ, ψ)".
  for (std::size_t i = 0; i < kAxes.size();) {
    std::size_t j = i;
    std::string axes;
    while (j < kAxes.size() && std::string(f.units[j]) == f.units[i])
      axes += std::string(axes.empty() ? "" : ", ") + kAxisSymbols[j++];
    out += std::string(out.empty() ? "" : ", ") + (*f.units[i] ? f.units[i] : "none") + " (" + axes + ")";
    i = j;
  }
  return out;
}

}  // namespace

const std::vector<MetricFamily>& metric_families() {
  static const std::vector<MetricFamily> table = [] {
    std::vector<MetricFamily> out;
    for (const Family& f : kFamilies) out.push_back({f.name, f.label, units_text(f), f.meaning});
    return out;
  }();
  return table;
}

const std::vector<MetricLabel>& metric_labels() {
  static const std::vector<MetricLabel> table = [] {
    std::vector<MetricLabel> out;
    for (const std::string& path : metric_paths()) {
      const Family* hit = nullptr;
      std::string rest;
      for (const Family& f : kFamilies) {
        const std::string n = f.name;
        if (path == n)
          hit = &f;
        else if (path.size() > n.size() && path.compare(0, n.size(), n) == 0 && path[n.size()] == '/') {
          hit = &f;
          rest = path.substr(n.size() + 1);
        }
        if (hit) break;
      }
      if (!hit) throw std::logic_error("engine/labels.cpp: no label for the metric " + path);
      MetricLabel m{path, hit->name, hit->label, hit->units[0]};
      if (hit->name == std::string("estimation/nees_mean_bounds")) {
        m.label += rest == "0" ? " low" : " high";
      } else if (!rest.empty()) {
        std::size_t i = 0;
        while (i < kAxes.size() && rest != kAxes[i]) ++i;
        if (i == kAxes.size() || hit->units[i] == nullptr)
          throw std::logic_error("engine/labels.cpp: no axis " + rest + " for the metric " + path);
        m.label += std::string(" ") + kAxisSymbols[i];
        m.unit = hit->units[i];
      }
      out.push_back(std::move(m));
    }
    return out;
  }();
  return table;
}

json labels_json() {
  std::map<std::string, std::string> meaning;
  json families = json::array();
  for (const MetricFamily& f : metric_families()) {
    families.push_back({{"name", f.name}, {"label", f.label}, {"units", f.units}, {"meaning", f.meaning}});
    meaning[f.name] = f.meaning;
  }
  json metrics = json::array();
  for (const MetricLabel& m : metric_labels())
    metrics.push_back({{"path", m.path},
                       {"family", m.family},
                       {"label", m.label},
                       {"unit", m.unit},
                       {"meaning", meaning[m.family]}});
  json fields = json::array();
  for (const config::FieldLabel& f : config::field_labels())
    fields.push_back({{"pointer", f.pointer}, {"label", f.label}, {"unit", f.unit}, {"meaning", f.meaning}});
  return {{"metric_families", families}, {"metrics", metrics}, {"fields", fields}};
}

}  // namespace octosim::engine
