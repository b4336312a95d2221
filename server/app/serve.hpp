#pragma once
/// `octosim serve`: the HTTP/WebSocket server (PRODUCT.md "Command line"). Every flag also
/// reads an environment variable (OCTOSIM_PORT, ...); a flag wins over its variable.

#include <cstdint>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace octosim::app {

struct ServeOptions {
  int port = 8080;
  std::string host = "127.0.0.1";
  std::string db = "data/octosim.db";
  std::string web = "web";
  int workers = 0;         // 0: the number of cores
  double run_rate = 10.0;  // run creations per second per client address; 0: no limit
  double run_burst = 30.0;
  std::vector<std::string> allow_origins;
  std::string token;
  std::string migrations;  // empty: db/ next to the binary, else the source tree's db/
  std::int64_t max_runs = 0;
  double max_db_mb = 0;
  int queue = 64;
  int io_threads = 2;
  int max_ws_clients = 256;
  bool quiet = false;
};

/// Registers the `serve` subcommand (its flags and environment variables) on `app`.
CLI::App* add_serve_command(CLI::App& app, ServeOptions& options);
/// Runs the server until SIGINT/SIGTERM; exit code (0 after a clean stop).
int cmd_serve(const ServeOptions& options, const char* argv0);

/// Registers `openapi` (prints the OpenAPI document, the source of api/openapi.yaml).
CLI::App* add_openapi_command(CLI::App& app);
int cmd_openapi();

}  // namespace octosim::app
