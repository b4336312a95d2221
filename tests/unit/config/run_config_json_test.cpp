#include "config/run_config_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "config/presets.hpp"

namespace octosim::config {
namespace {

using nlohmann::json;

// The single error a document produces, as "pointer: detail".
std::string only_error(const json& doc) {
  const ParseResult r = parse_run_config(doc);
  EXPECT_FALSE(r.ok());
  if (r.errors.size() != 1) {
    std::string all;
    for (const auto& e : r.errors) all += e.message() + " | ";
    ADD_FAILURE() << "expected one error, got " << r.errors.size() << ": " << all;
    return all;
  }
  return r.errors[0].message();
}

TEST(RunConfigJsonTest, EmptyDocumentIsTheDefaultPreset) {
  const ParseResult r = parse_run_config(json::object());
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config->scenario, RunConfig{}.scenario);
  EXPECT_EQ(r.config->duration, 120.0);
}

TEST(RunConfigJsonTest, PresetThenFieldsOverride) {
  const ParseResult r =
      parse_run_config(json{{"scenario", "paper"}, {"duration", 70.0}, {"plant", {{"mass", 2.0}}}});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config->duration, 70.0);
  EXPECT_EQ(r.config->plant.mass, 2.0);
  EXPECT_EQ(r.config->plant.Ix, 0.042);                           // untouched default
  EXPECT_EQ(r.config->disturbances.wind, sim::WindModel::paper);  // from the preset
  ASSERT_EQ(r.config->variations.size(), 1u);
  EXPECT_EQ(r.config->variations[0].mass_scale, 1.5);
}

TEST(RunConfigJsonTest, EveryPresetRoundTripsThroughItsNormalisedJson) {
  for (const auto& p : preset_list()) {
    const json once = to_json(*preset(p.name));
    const ParseResult r = parse_run_config(once);
    ASSERT_TRUE(r.ok()) << p.name << ": " << (r.errors.empty() ? "" : r.errors[0].message());
    EXPECT_EQ(to_json(*r.config), once) << p.name;
  }
}

TEST(RunConfigJsonTest, ErrorsNameTheFieldAndTheReason) {
  EXPECT_EQ(only_error(json{{"plant", {{"mass", -1}}}}), "/plant/mass: must be in (0, 1000] kg, got -1 kg");
  EXPECT_EQ(only_error(json{{"duration", 0}}), "/duration: must be in (0, 3600] s, got 0 s");
  EXPECT_EQ(only_error(json{{"duration", "long"}}), "/duration: must be a number, got \"long\"");
  EXPECT_EQ(only_error(json{{"plant", {{"mas", 1.0}}}}), "/plant/mas: unknown field");
  EXPECT_EQ(only_error(json{{"bogus", 1}}), "/bogus: unknown field");
  EXPECT_EQ(only_error(json{{"plant", 3}}), "/plant: must be an object, got 3");
  EXPECT_EQ(only_error(json{{"plant", {{"rotational_drag", "quadratic"}}}}),
            "/plant/rotational_drag: must be one of \"paper\", \"signed\", got \"quadratic\"");
  EXPECT_EQ(
      only_error(json{{"controller", {{"type", "lqr"}}}}),
      "/controller/type: must be one of \"it2_adaptive\", \"t1_adaptive\", \"smc\", \"pid\", got \"lqr\"");
  EXPECT_EQ(only_error(json{{"record_every", 2.5}}), "/record_every: must be an integer, got 2.5");
  EXPECT_EQ(only_error(json{{"record_every", 0}}), "/record_every: must be in [1, 1000000], got 0");
  EXPECT_EQ(only_error(json{{"seed", -3}}), "/seed: must be in [0, 9007199254740991], got -3");
  EXPECT_EQ(only_error(json{{"controller", {{"cold_start", 1}}}}),
            "/controller/cold_start: must be true or false, got 1");
  EXPECT_EQ(only_error(json{{"name", std::string(201, 'a')}}),
            "/name: must be at most 200 bytes (UTF-8), got 201 bytes");
  EXPECT_EQ(only_error(json{{"scenario", "moon"}}),
            "/scenario: must be one of \"hover\", \"paper_nominal\", \"paper\", \"helix\", \"figure8\", "
            "\"rotor_failure\", \"sensor_fusion\", \"realistic_hover\", \"realistic_paper\", got \"moon\"");
  EXPECT_EQ(only_error(json{{"scenario", 5}}), "/scenario: must be a string, got 5");
  EXPECT_EQ(only_error(json::array()), "the run config must be a JSON object, got an empty array");
}

TEST(RunConfigJsonTest, ArrayAndListErrorsPointIntoTheArray) {
  EXPECT_EQ(only_error(json{{"controller", {{"x", {{"gamma", {1, 2, 3}}}}}}}),
            "/controller/x/gamma: must be an array of 4 numbers, got an array of 3 items");
  EXPECT_EQ(only_error(json{{"controller", {{"x", {{"gamma", {1, 2, -3, 4}}}}}}}),
            "/controller/x/gamma/2: must be in [0, 1000000000], got -3");
  EXPECT_EQ(only_error(json{{"faults", {{{"t", 1.0}, {"rotor", 9}}}}}),
            "/faults/0/rotor: must be in [1, 8], got 9");
  EXPECT_EQ(only_error(json{{"faults", {{{"t", 1.0}, {"rotr", 2}}}}}), "/faults/0/rotr: unknown field");
  EXPECT_EQ(only_error(json{{"faults", {1}}}), "/faults/0: must be an object, got 1");
  EXPECT_EQ(only_error(json{{"disturbances", {{"gusts", {{{"duration", 0}}}}}}}),
            "/disturbances/gusts/0/duration: must be in (0, 3600] s, got 0 s");
  json many = json::array();
  for (int i = 0; i < 65; ++i) many.push_back({{"t", 1.0}});
  EXPECT_EQ(only_error(json{{"variations", many}}),
            "/variations: must have at most 64 items, got an array of 65 items");
}

TEST(RunConfigJsonTest, ReferenceFieldsDependOnItsType) {
  ParseResult r = parse_run_config(json{{"reference", {{"type", "helix"}, {"radius", 2.0}}}});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config->reference.radius, 2.0);
  EXPECT_EQ(only_error(json{{"reference", {{"type", "hover"}, {"radius", 2.0}}}}),
            "/reference/radius: unknown field");
  const json echoed = to_json(*r.config)["reference"];
  EXPECT_TRUE(echoed.contains("climb_rate"));
  EXPECT_FALSE(echoed.contains("steps"));
}

TEST(RunConfigJsonTest, CrossFieldChecks) {
  EXPECT_EQ(only_error(json{{"dt_control", 0.0015}}),
            "/dt_control: must be a whole multiple of dt_plant (0.001 s), got 0.0015 s");
  EXPECT_EQ(only_error(json{{"duration", 0.01}, {"dt_control", 0.1}, {"dt_plant", 0.01}}),
            "/dt_control: must be <= duration (0.01 s), got 0.1 s");
  EXPECT_EQ(only_error(json{{"controller", {{"z", {{"theta_g_bounds", {2, 1}}}}}}}),
            "/controller/z/theta_g_bounds: lower bound must be < upper bound, got [2, 1]");
  EXPECT_EQ(
      only_error(json{{"reference", {{"type", "waypoints"}, {"waypoints", {{{"t", 5.0}}, {{"t", 4.0}}}}}}}),
      "/reference/waypoints/1/t: must be after the previous waypoint (5 s), got 4 s");
  EXPECT_EQ(
      only_error(json{{"dt_plant", 1e-5}, {"dt_control", 1e-5}, {"duration", 3600}}),
      "/duration: duration / dt_plant must be <= 100000000 plant steps, got 360000000 (3600 s / 0.00001 s)");
  const ParseResult ok = parse_run_config(json{{"dt_plant", 0.0005}, {"dt_control", 0.002}});
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok.config->plant_steps_per_control(), 4);
}

TEST(RunConfigJsonTest, SeveralErrorsAreAllReported) {
  const ParseResult r = parse_run_config(json{{"duration", -1}, {"plant", {{"mass", 0}, {"Ix", "a"}}}});
  ASSERT_EQ(r.errors.size(), 3u);
}

TEST(RunConfigJsonTest, TextParsingReportsSyntaxAndDepth) {
  ParseResult r = parse_run_config_text("{\"duration\": ");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].pointer, "");
  EXPECT_NE(r.errors[0].detail.find("invalid JSON"), std::string::npos);
  std::string deep = "{\"name\":" + std::string(40, '[') + std::string(40, ']') + "}";
  r = parse_run_config_text(deep);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors[0].detail.find("nesting"), std::string::npos);
  EXPECT_TRUE(parse_run_config_text("{\"duration\": 5}").ok());
}

TEST(RunConfigJsonTest, SetOverridesParseValuesAsJsonElseString) {
  json doc = json::object();
  EXPECT_FALSE(apply_override(doc, "plant.mass=2.5").has_value());
  EXPECT_FALSE(apply_override(doc, "plant.rotational_drag=signed").has_value());
  EXPECT_FALSE(apply_override(doc, "controller.x.gamma=[1,2,3,4]").has_value());
  EXPECT_EQ(doc["plant"]["mass"], 2.5);
  EXPECT_EQ(doc["plant"]["rotational_drag"], "signed");
  const ParseResult r = parse_run_config(doc);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config->plant.rotational_drag, sim::RotationalDrag::signed_);
  EXPECT_EQ(r.config->controller.adaptive.axes[0].gamma[3], 4.0);
  EXPECT_TRUE(apply_override(doc, "novalue").has_value());
  EXPECT_TRUE(apply_override(doc, "plant.mass.x=1").has_value());  // through a number
  EXPECT_TRUE(apply_override(doc, "plant..mass=1").has_value());
}

TEST(RunConfigJsonTest, OptionalThetaGInitAcceptsNull) {
  ParseResult r = parse_run_config(json{{"controller", {{"x", {{"theta_g_init", 5.0}}}}}});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config->controller.adaptive.axes[0].theta_g_init.value(), 5.0);
  r = parse_run_config(json{{"controller", {{"x", {{"theta_g_init", nullptr}}}}}});
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.config->controller.adaptive.axes[0].theta_g_init.has_value());
  EXPECT_EQ(only_error(json{{"controller", {{"x", {{"theta_g_init", 50.0}}}}}}),
            "/controller/x/theta_g_init: must lie within theta_g_bounds, got 50");
}

TEST(RunConfigJsonTest, DrydenTurbulenceAndWindScaleFields) {
  const ParseResult r = parse_run_config(json{{"scenario", "hover"},
                                              {"disturbances",
                                               {{"wind", "dryden"},
                                                {"wind_scale", 0.5},
                                                {"dryden",
                                                 {{"intensity", "moderate"},
                                                  {"altitude", 30},
                                                  {"direction", 1.0},
                                                  {"drag", 0.3},
                                                  {"mean_wind", true}}}}}});
  ASSERT_TRUE(r.ok()) << r.errors[0].message();
  const sim::DisturbanceConfig& d = r.config->disturbances;
  EXPECT_EQ(d.wind, sim::WindModel::dryden);
  EXPECT_EQ(d.wind_scale, 0.5);
  EXPECT_EQ(d.dryden.intensity, sim::TurbulenceIntensity::moderate);
  EXPECT_FALSE(d.dryden.w20.has_value());
  EXPECT_EQ(d.dryden.altitude, 30.0);
  EXPECT_EQ(d.dryden.direction, 1.0);
  EXPECT_EQ(d.dryden.drag, 0.3);
  EXPECT_TRUE(d.dryden.mean_wind);
  const json echoed = to_json(*r.config)["disturbances"];
  EXPECT_EQ(echoed["dryden"]["w20"], nullptr);
  EXPECT_EQ(echoed["dryden"]["intensity"], "moderate");
  EXPECT_EQ(
      parse_run_config(json{{"disturbances", {{"dryden", {{"w20", 12.5}}}}}}).config->disturbances.dryden.w20,
      12.5);
  // The defaults: light turbulence at 10 m through 0.25 kg/s of drag, the paper's wind unscaled.
  const sim::DisturbanceConfig def;
  EXPECT_EQ(def.wind_scale, 1.0);
  EXPECT_EQ(def.dryden.intensity, sim::TurbulenceIntensity::light);
  EXPECT_EQ(def.dryden.altitude, 10.0);
  EXPECT_EQ(def.dryden.drag, 0.25);
  EXPECT_FALSE(def.dryden.mean_wind);
}

TEST(RunConfigJsonTest, DrydenErrorsNameThePointer) {
  EXPECT_EQ(only_error(json{{"disturbances", {{"wind", "gale"}}}}),
            "/disturbances/wind: must be one of \"none\", \"paper\", \"constant\", \"dryden\", got \"gale\"");
  EXPECT_EQ(only_error(json{{"disturbances", {{"dryden", {{"altitude", 2}}}}}}),
            "/disturbances/dryden/altitude: must be in [3.048, 304.8] m, got 2 m");
  EXPECT_EQ(only_error(json{{"disturbances", {{"dryden", {{"altitude", 400}}}}}}),
            "/disturbances/dryden/altitude: must be in [3.048, 304.8] m, got 400 m");
  EXPECT_EQ(
      only_error(json{{"disturbances", {{"dryden", {{"intensity", "extreme"}}}}}}),
      "/disturbances/dryden/intensity: must be one of \"light\", \"moderate\", \"severe\", got \"extreme\"");
  EXPECT_EQ(only_error(json{{"disturbances", {{"dryden", {{"w20", -1}}}}}}),
            "/disturbances/dryden/w20: must be in [0, 50] m/s, got -1 m/s");
  EXPECT_EQ(only_error(json{{"disturbances", {{"dryden", {{"drag", -0.1}}}}}}),
            "/disturbances/dryden/drag: must be in [0, 100] kg/s, got -0.1 kg/s");
  EXPECT_EQ(
      only_error(json{{"disturbances", {{"dryden", {{"direction", 7}}}}}}),
      "/disturbances/dryden/direction: must be in [-6.283185307179586, 6.283185307179586] rad, got 7 rad");
  EXPECT_EQ(only_error(json{{"disturbances", {{"dryden", {{"mean_wind", "yes"}}}}}}),
            "/disturbances/dryden/mean_wind: must be true or false, got \"yes\"");
  EXPECT_EQ(only_error(json{{"disturbances", {{"dryden", {{"sigma", 1}}}}}}),
            "/disturbances/dryden/sigma: unknown field");
  EXPECT_EQ(only_error(json{{"disturbances", {{"dryden", 3}}}}),
            "/disturbances/dryden: must be an object, got 3");
  EXPECT_EQ(only_error(json{{"disturbances", {{"wind_scale", -1}}}}),
            "/disturbances/wind_scale: must be in [0, 100], got -1");
}

// Values inside their fields' ranges that the flight still cannot use: each refused here with
// its field named, where before they failed inside the engine (exit 1, a REST run "failed"
// after 201) or flew into a wrong answer.
TEST(RunConfigJsonTest, ValuesTheFlightCannotUseAreRefusedAtTheEdge) {
  EXPECT_EQ(
      only_error(json{{"controller", {{"prior", {{"mass", 0.4}}}}}}),
      "/controller/prior/mass: the prior's 1/mass = 2.5 is θ_g's initial value and must lie within "
      "controller.z.theta_g_bounds [0.2, 2]: change it, widen the bounds or set controller.z.theta_g_init");
  EXPECT_EQ(only_error(json{{"controller", {{"prior", {{"Ix", 0.001}}}}}}),
            "/controller/prior/Ix: the prior's 1/Ix = 1000 is θ_g's initial value and must lie within "
            "controller.phi.theta_g_bounds [5, 100]: change it, widen the bounds or set "
            "controller.phi.theta_g_init");
  EXPECT_EQ(
      only_error(json{{"controller", {{"x", {{"theta_g_bounds", {20, 30}}}}}}}),
      "/controller/x/theta_g_bounds: the prior's g = 9.81 is θ_g's initial value and must lie within "
      "controller.x.theta_g_bounds [20, 30]: change it, widen the bounds or set controller.x.theta_g_init");
  // The prior only sets θ_g's start when nothing else does, and only the adaptive laws have one.
  EXPECT_TRUE(
      parse_run_config(json{{"controller", {{"prior", {{"mass", 0.4}}}, {"z", {{"theta_g_init", 1.0}}}}}})
          .ok());
  EXPECT_TRUE(
      parse_run_config(json{{"controller", {{"prior", {{"mass", 0.4}}}, {"cold_start", true}}}}).ok());
  EXPECT_TRUE(parse_run_config(json{{"controller", {{"prior", {{"mass", 0.4}}}, {"type", "pid"}}}}).ok());

  EXPECT_EQ(only_error(json{{"plant", {{"motor_tau", 1e-4}}}}),
            "/plant/motor_tau: must be 0 (no lag) or at least dt_plant (0.001 s): a shorter lag is not "
            "resolved by the plant's step (lower dt_plant to model it), got 0.0001 s");
  EXPECT_TRUE(parse_run_config(json{{"plant", {{"motor_tau", 1e-4}}}, {"dt_plant", 1e-4}}).ok());
  EXPECT_EQ(
      only_error(json{{"controller", {{"stack", {{"enabled", true}, {"disturbance_cutoff", 500}}}}}}),
      "/controller/stack/disturbance_cutoff: must be below the control rate's Nyquist frequency (500 Hz, "
      "dt_control 0.001 s), got 500 Hz");
  EXPECT_EQ(only_error(json{{"sensors", {{"mocap", {{"rate", 1e-9}}}}}}),
            "/sensors/mocap/rate: must be in [0.01, 1000] Hz, got 1e-9 Hz");
  EXPECT_EQ(only_error(json{{"initial_state", {{"z", -1}}}}),
            "/initial_state/z: must be in [0, 1000] SI, got -1 SI");
  EXPECT_TRUE(parse_run_config(json{{"initial_state", {{"x", -1}}}}).ok());
}

}  // namespace
}  // namespace octosim::config
