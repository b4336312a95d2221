#pragma once
/// Telemetry rows as JSON messages for Foxglove, Lichtblick and PlotJuggler: the topics, their
/// JSON Schemas (message encoding "json", schema encoding "jsonschema") and the messages built
/// from one row. Used by the MCAP export; a live Foxglove WebSocket can send the same messages.
///
/// Topics (all times are the message's log time, see mcap_export.hpp):
///   /tf          foxglove.FrameTransforms: world → base_link from x, y, z and the Z-Y-X Euler
///                angles φ, θ, ψ (every row); base_link → rotor_1..8 (fixed, from the coaxial X
///                geometry of sim/coaxial_x_effectiveness, with each scene update)
///   /scene       foxglove.SceneUpdate every kScenePeriod of simulated time: arms and rotors
///                (coloured by thrust, blue 0 → red thrust_max), the reference and flown paths
///                as line strips (the part since the last update, so each message stays small)
///   /state /reference /thrusts /disturbance /plant /controller
///                octosim.* objects of the telemetry columns (t and the columns of their groups;
///                /controller: u1..u6 and the estimate columns the run has)
///   /events      foxglove.Log, one per run event (name = kind; faults are warnings)
///   /metrics     octosim.Metrics, once at the end
/// The foxglove.* schemas have the names and fields of foxglove's own JSON schemas
/// (npm @foxglove/schemas; tests/node/mcap_test.mjs compares them); JSON numbers that are not
/// finite are written as null where our own schemas allow it, and a row whose pose is not
/// finite has no /tf or /scene message.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sim/plant_params.hpp"

namespace octosim::export_ {

/// navigation: runs with an estimator only (the topic is left out of other runs' files and feeds).
enum class Topic {
  tf,
  scene,
  state,
  reference,
  thrusts,
  disturbance,
  plant,
  controller,
  events,
  metrics,
  navigation
};

struct TopicSpec {
  Topic topic;
  std::string name;         // "/tf"
  std::string schema_name;  // "foxglove.FrameTransforms"
  std::string schema;       // the JSON Schema text
};

/// A run event as the export sees it.
struct RunEvent {
  double t = 0.0;
  std::string kind;
  std::string detail;  // human-readable, or JSON text
};

/// Simulated seconds between two /scene messages, and between two points of the paths.
inline constexpr double kScenePeriod = 0.1;
inline constexpr double kPathPointPeriod = 0.02;

/// The foxglove.* schemas this export uses (also for tests).
std::string foxglove_schema(std::string_view name);  // "foxglove.FrameTransforms", ...

class FoxgloveMessages {
 public:
  /// `columns`: the run's telemetry column names, in row order. Throws std::invalid_argument when
  /// a base column (t, x, ..., F8, ...) is missing. `frame_prefix` goes before the vehicle's
  /// frames (base_link, rotor_k): several runs in one viewer each have their own ("<id>/").
  FoxgloveMessages(const std::vector<std::string>& columns, const sim::PlantParams& plant,
                   std::string frame_prefix = "");

  const std::vector<TopicSpec>& topics() const { return topics_; }

  using Emit = std::function<void(Topic topic, std::string_view json)>;
  /// The messages of one row (row[i] is columns[i]), time_ns its log time. Keeps the path since
  /// the last scene update and when the next one is due.
  void row(std::span<const double> row, std::uint64_t time_ns, const Emit& emit);
  std::string event(const RunEvent& e, std::uint64_t time_ns) const;
  /// {"run": run, "metrics": metrics}: run holds id, name, scenario, controller, status.
  std::string metrics(const nlohmann::json& run, const nlohmann::json& metrics) const;

 private:
  struct Group {
    Topic topic;
    std::vector<int> columns;  // indices into the row
  };
  std::string transforms(std::span<const double> row, std::uint64_t time_ns, bool with_rotors) const;
  std::string scene(std::span<const double> row, std::uint64_t time_ns);

  std::vector<std::string> columns_;
  std::vector<TopicSpec> topics_;
  std::vector<Group> groups_;
  sim::PlantParams plant_;
  std::string base_frame_, frame_prefix_;
  int i_t_, i_x_, i_y_, i_z_, i_phi_, i_theta_, i_psi_, i_xd_, i_yd_, i_zd_, i_f1_;
  double next_scene_t_ = -1e300, next_path_t_ = -1e300;
  std::vector<std::array<double, 3>> flown_, reference_;  // path points since the last scene
  long scene_count_ = 0;
};

}  // namespace octosim::export_
