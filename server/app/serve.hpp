#pragma once
/// `octosim serve`: the HTTP/WebSocket server (README, "octosim serve"). Every flag also
/// reads an environment variable (OCTOSIM_PORT, ...); a flag wins over its variable.

#include <cstdint>
#include <string>
#include <vector>

#include "engine/run_manager.hpp"
#include "http/api.hpp"
#include "http/server.hpp"
#include "service/run_service.hpp"
#include "service/sweep_service.hpp"

namespace CLI {
class App;
}

namespace octosim::app {

/// Everything `octosim serve` is configured by. Each default lives once, in the struct of the
/// part it configures (http::ServerOptions, http::ApiOptions, engine::EngineOptions,
/// service::ServiceOptions, service::SweepServiceOptions): the flags, their OCTOSIM_* variables and --help
/// read them there.
struct ServeOptions {
  std::string db = "data/octosim.db";
  std::string web = "web";
  std::string lessons = "lessons";  // lessons/README.md
  std::string migrations;           // empty: db/ next to the binary, else the source tree's db/
  std::int64_t max_runs = 0;
  double max_db_mb = 0;
  bool quiet = false;
  http::ServerOptions server;
  http::ApiOptions api;
  engine::EngineOptions engine;
  service::ServiceOptions service;
  service::SweepServiceOptions sweeps;
};

/// Registers the `serve` subcommand (its flags and environment variables) on `app`.
CLI::App* add_serve_command(CLI::App& app, ServeOptions& options);
/// Runs the server until SIGINT/SIGTERM; exit code (0 after a clean stop).
int cmd_serve(const ServeOptions& options, const char* argv0);

/// Registers `openapi` (prints the OpenAPI document, the source of api/openapi.yaml).
CLI::App* add_openapi_command(CLI::App& app);
int cmd_openapi();

}  // namespace octosim::app
