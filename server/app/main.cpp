// The `octosim` command line: the only place that wires the layers together.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.hpp"
#include "app/serve.hpp"
#include "app/sweep_commands.hpp"
#include "control/fuzzy/simd.hpp"

int main(int argc, char** argv) {
  CLI::App app{"octosim: a coaxial octorotor flown by an interval type-2 fuzzy adaptive controller"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(OCTOSIM_VERSION) + " (" + OCTOSIM_GIT_COMMIT + ")");

  octosim::app::RunOptions run_opts;
  auto* run = app.add_subcommand("run", "fly one run headless and print its metrics (JSON)");
  run->add_option("config", run_opts.config_path, "run config JSON file (fields: docs/config-reference.md)");
  run->add_option("--scenario", run_opts.scenario, "preset: " + octosim::app::preset_names());
  run->add_option("--controller", run_opts.controller, "it2_adaptive, t1_adaptive, smc or pid");
  run->add_option("--set", run_opts.sets, "override a field: key.path=value (value as JSON, else string)");
  run->add_option("--csv", run_opts.csv_path, "write the recorded telemetry as CSV");
  run->add_option("--metrics", run_opts.metrics_path, "also write the metrics JSON to this file");
  auto* mcap = run->add_option(
      "--mcap", run_opts.mcap_path,
      "write the recorded telemetry, events and metrics as MCAP (Foxglove, Lichtblick, PlotJuggler)");
  // Without --mcap there is no file for these to shape: an error, not a flag silently ignored.
  run->add_option("--mcap-compression", run_opts.mcap_compression,
                  "chunk compression of --mcap: zstd (the default when built with libzstd) or none")
      ->needs(mcap);
  run->add_option("--mcap-profile", run_opts.mcap_profile,
                  "the MCAP Header's profile: empty (the default) or foxglove")
      ->needs(mcap);
  run->add_option("--record-every", run_opts.record_every, "keep one telemetry row every N control steps");
  run->add_option("--internals", run_opts.internals_axis,
                  "print the controller internals of this axis (x, y, z, phi, theta, psi) at --at, as JSON");
  run->add_option("--at", run_opts.internals_at,
                  "with --internals: the simulated time [s] of the control step shown");

  octosim::app::CompareOptions cmp_opts;
  auto* cmp = app.add_subcommand("compare", "fly one scenario with several controllers and compare metrics");
  cmp->add_option("config", cmp_opts.run.config_path,
                  "run config JSON file (fields: docs/config-reference.md)");
  cmp->add_option("--scenario", cmp_opts.run.scenario, "preset: " + octosim::app::preset_names())->required();
  cmp->add_option("--controllers", cmp_opts.controllers, "comma-separated controller types")
      ->required()
      ->delimiter(',');
  cmp->add_option("--set", cmp_opts.run.sets, "override a field: key.path=value");
  cmp->add_flag("--json", cmp_opts.json, "print JSON instead of a table");

  auto* scenarios =
      app.add_subcommand("scenarios", "list the scenario presets with their full configs (JSON)");

  auto* labels = app.add_subcommand(
      "labels",
      "print every metric and config field with its human label and unit (JSON, as GET /api/labels)");

  octosim::app::SweepOptions sweep_opts;
  auto* sweep = octosim::app::add_sweep_command(app, sweep_opts);

  octosim::app::ServeOptions serve_opts;
  auto* serve = octosim::app::add_serve_command(app, serve_opts);
  auto* openapi = octosim::app::add_openapi_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  // A width the kernels do not know would be read as `best`: refuse it before anything flies.
  if (*run || *cmp || *sweep || *serve)
    if (const auto e = octosim::control::simd::environment_error()) {
      std::fprintf(stderr, "octosim: %s\n", e->c_str());
      return octosim::app::kExitBadConfig;
    }
  try {
    if (*run) return octosim::app::cmd_run(run_opts);
    if (*cmp) return octosim::app::cmd_compare(cmp_opts);
    if (*scenarios) return octosim::app::cmd_scenarios();
    if (*labels) return octosim::app::cmd_labels();
    if (*sweep) return octosim::app::cmd_sweep(sweep_opts);
    if (*serve) return octosim::app::cmd_serve(serve_opts, argc > 0 ? argv[0] : nullptr);
    if (*openapi) return octosim::app::cmd_openapi();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "octosim: %s\n", e.what());
    return 1;
  }
  return 1;
}
