#pragma once
/// Telemetry rows as JSON messages for Foxglove, Lichtblick and PlotJuggler: the topics, their
/// JSON Schemas (message encoding "json", schema encoding "jsonschema") and the messages built
/// from one row. Used by the MCAP export and by the live feed (foxglove/foxglove_feed.hpp).
///
/// Topics (all times are the message's log time, see mcap_export.hpp):
///   /tf          foxglove.FrameTransforms: world → base_link from x, y, z and the Z-Y-X Euler
///                angles φ, θ, ψ (every row); base_link → rotor_1..8 (fixed, from the coaxial X
///                geometry of sim/coaxial_x_effectiveness, with each scene update)
///   /scene       foxglove.SceneUpdate at the scene rows (below), two messages: the vehicle
///                (arms and rotors coloured by thrust, blue 0 → red thrust_max), then the
///                reference and flown paths as line strips (the piece since the last scene row,
///                so each message stays small; left out while a piece has fewer than 2 points)
///   /state /reference /thrusts /disturbance /plant /controller
///                octosim.* objects of the telemetry columns (t and the columns of their groups;
///                /controller: u1..u6 and the estimate columns the run has)
///   /events      foxglove.Log, one per run event (name = kind; faults are warnings; message =
///                the event's text, as the API's events and the CLI's JSON have it)
///   /metrics     octosim.Metrics, once at the end
///
/// Scene rows, path points: recorded row n (t = n · record_every · dt_control) is a scene row
/// when it begins a block of round(kScenePeriod / row period) rows, a path point when it begins
/// one of round(kPathPointPeriod / row period): the first row of each block that the file has.
/// So a file of every recorded row and a live feed (RowFeed::live) that gets any of them
/// decide alike from the row's t alone, whenever the feed joined the run.
///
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

#include "engine/simulation.hpp"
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

/// Where a run's rows lie in time: recorded row n is control step n · record_every, at
/// t = (n · record_every) · dt_control (engine/simulation.cpp).
struct RowGrid {
  double dt_control = 0.001;  // [s]
  int record_every = 10;
  /// The row index of a row's t.
  long long index(double t) const;
  /// The t of the last row recorded by a run that stepped until `sim_time` (0 when none was).
  double last_row_t(double sim_time) const;
};

/// What the rows given to FoxgloveMessages::row are.
///   file: all the file holds (every recorded row, or a download's slice or every k-th):
///         each block's first given row is its scene row (and path point).
///   live: some of the recorded rows, from whenever the feed joined (a live feed's frames): each
///         message is the one a file of every recorded row has at that log time, and a paths
///         message is sent only when every path point of its piece came (else left out).
enum class RowFeed { file, live };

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
  FoxgloveMessages(const std::vector<std::string>& columns, const sim::PlantParams& plant, RowGrid grid,
                   RowFeed feed = RowFeed::file, std::string frame_prefix = "");

  const std::vector<TopicSpec>& topics() const { return topics_; }

  using Emit = std::function<void(Topic topic, std::string_view json)>;
  /// The messages of one row (row[i] is columns[i]), time_ns its log time. Keeps the path since
  /// the last scene row.
  void row(std::span<const double> row, std::uint64_t time_ns, const Emit& emit);
  /// The /events message of a run event: the one function for the CLI's file, the server's file
  /// and the live feed, each handing it the engine's event (its detail the event's text).
  std::string event(const engine::FlightEvent& e, std::uint64_t time_ns) const;
  /// {"run": run, "metrics": metrics}: run holds id, name, scenario, controller, status.
  std::string metrics(const nlohmann::json& run, const nlohmann::json& metrics) const;

 private:
  struct Group {
    Topic topic;
    std::vector<int> columns;  // indices into the row
  };
  std::string transforms(std::span<const double> row, std::uint64_t time_ns, bool with_rotors) const;
  std::string vehicle(std::span<const double> row, std::uint64_t time_ns) const;
  std::string paths(std::uint64_t time_ns, long long block) const;
  bool starts_block(long long n, long long rows_per_block) const;

  std::vector<std::string> columns_;
  std::vector<TopicSpec> topics_;
  std::vector<Group> groups_;
  sim::PlantParams plant_;
  std::string base_frame_, frame_prefix_;
  int i_t_, i_x_, i_y_, i_z_, i_phi_, i_theta_, i_psi_, i_xd_, i_yd_, i_zd_, i_f1_;
  RowGrid grid_;
  RowFeed feed_;
  long long scene_rows_, path_rows_;                      // rows per block
  long long prev_n_ = -1;                                 // the last row given (file)
  long long last_path_n_;                                 // the last path-point row given
  bool piece_whole_ = true;                               // live: every path point of the piece so far came
  std::vector<std::array<double, 3>> flown_, reference_;  // path points since the last scene
};

}  // namespace octosim::export_
