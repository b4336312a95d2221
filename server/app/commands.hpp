#pragma once
/// The command-line subcommands. Exit codes: 0 completed, 3 diverged (compare: any of its runs),
/// 6 grounded (ran to the end resting on the ground; compare: any of its runs, none diverged),
/// 2 bad config, arguments or environment (one line on stderr naming the field, flag or
/// variable), 1 any other failure (a file that cannot be read or written among them).

#include <optional>
#include <string>
#include <vector>

namespace octosim::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadConfig = 2;
inline constexpr int kExitDiverged = 3;
inline constexpr int kExitGrounded = 6;  // 4 and 5 are sweep's (app/sweep_commands.hpp)

struct RunOptions {
  std::string config_path;
  std::string scenario;
  std::string controller;
  std::vector<std::string> sets;
  std::string csv_path;
  std::string metrics_path;
  std::string mcap_path;         // the recorded telemetry as MCAP (export/mcap_export.hpp)
  std::string mcap_compression;  // "zstd", "none"; "" = zstd when built with it
  std::string mcap_profile;      // the MCAP Header's profile: "" or "foxglove"
  std::optional<int> record_every;
  std::string internals_axis;  // --internals: fly to --at and print that axis's internals instead
  std::string internals_at;    // --at [s]
};

struct CompareOptions {
  RunOptions run;
  std::vector<std::string> controllers;
  bool json = false;
};

/// The whole file as text. A file that cannot be read throws std::runtime_error
/// "PATH: cannot read: <the system's reason>", an I/O failure (exit 1 through main).
std::string read_text_file(const std::string& path);

/// The preset names, comma-separated, for the help texts (from the one list of presets).
std::string preset_names();

int cmd_run(const RunOptions& opts);
int cmd_compare(const CompareOptions& opts);
int cmd_scenarios();
/// The label table (GET /api/labels): every metric and config field with its label and unit.
int cmd_labels();

}  // namespace octosim::app
