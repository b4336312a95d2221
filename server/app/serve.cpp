#include "app/serve.hpp"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <system_error>

#include "app/commands.hpp"
#include "engine/run_manager.hpp"
#include "http/api.hpp"
#include "http/openapi.hpp"
#include "http/run_recorder.hpp"
#include "http/server.hpp"
#include "store/store.hpp"

namespace octosim::app {

namespace fs = std::filesystem;

CLI::App* add_serve_command(CLI::App& app, ServeOptions& o) {
  auto* s = app.add_subcommand("serve", "serve the dashboard, the REST API and the WebSocket streams");
  s->add_option("--port", o.port, "TCP port (0: any free port)")
      ->envname("OCTOSIM_PORT")
      ->check(CLI::Range(0, 65535));
  s->add_option("--host", o.host, "address to listen on (0.0.0.0: every interface)")->envname("OCTOSIM_HOST");
  s->add_option("--db", o.db, "SQLite database file")->envname("OCTOSIM_DB");
  s->add_option("--web", o.web, "folder of the dashboard's static files")->envname("OCTOSIM_WEB");
  s->add_option("--workers", o.workers, "simulation worker threads (0: one per core)")
      ->envname("OCTOSIM_WORKERS")
      ->check(CLI::Range(0, 256));
  s->add_option("--run-rate", o.run_rate, "runs created per second per client address (0: no limit)")
      ->envname("OCTOSIM_RUN_RATE")
      ->check(CLI::Range(0.0, 1e6));
  s->add_option("--run-burst", o.run_burst, "runs a client may create at once before --run-rate applies")
      ->envname("OCTOSIM_RUN_BURST")
      ->check(CLI::Range(1.0, 1e6));
  s->add_option("--allow-origin", o.allow_origins, "another origin allowed to use the API from a browser")
      ->envname("OCTOSIM_ALLOW_ORIGIN")
      ->delimiter(',');
  s->add_option("--token", o.token,
                "secret: creating, changing and deleting need Authorization: Bearer SECRET")
      ->envname("OCTOSIM_TOKEN");
  s->add_option("--migrations", o.migrations,
                "folder of the db/ migrations (default: found next to the binary)")
      ->envname("OCTOSIM_MIGRATIONS");
  s->add_option("--max-runs", o.max_runs,
                "keep at most this many runs (the oldest finished go first; 0: no limit)")
      ->envname("OCTOSIM_MAX_RUNS")
      ->check(CLI::Range(static_cast<std::int64_t>(0), static_cast<std::int64_t>(1) << 40));
  s->add_option("--max-db-mb", o.max_db_mb, "keep the database under this size [MiB] (0: no limit)")
      ->envname("OCTOSIM_MAX_DB_MB")
      ->check(CLI::Range(0.0, 1e7));
  s->add_option("--queue", o.queue, "runs that may wait for a worker before POST /api/runs answers 503")
      ->envname("OCTOSIM_QUEUE")
      ->check(CLI::Range(0, 100000));
  s->add_option("--io-threads", o.io_threads, "threads serving HTTP and WebSocket")
      ->envname("OCTOSIM_IO_THREADS")
      ->check(CLI::Range(1, 64));
  s->add_option("--max-ws-clients", o.max_ws_clients, "WebSocket viewers at once")
      ->envname("OCTOSIM_MAX_WS_CLIENTS")
      ->check(CLI::Range(1, 100000));
  s->add_flag("--quiet", o.quiet, "no start-up line on stderr");
  return s;
}

namespace {

/// The migrations folder: --migrations (or OCTOSIM_MIGRATIONS), else the store's search (./db,
/// db/ beside the binary or above it, share/octosim/db, the source tree's db/).
fs::path find_migrations(const ServeOptions& o) {
  if (!o.migrations.empty()) return o.migrations;
  return store::find_migrations_dir();
}

}  // namespace

int cmd_serve(const ServeOptions& o, const char* argv0) {
  if (o.token.find_first_of(" \t\r\n") != std::string::npos) {
    std::fprintf(stderr, "octosim: bad argument: --token must not contain whitespace\n");
    return kExitBadConfig;
  }
  store::StoreOptions so;
  so.migrations_dir = find_migrations(o);
  (void)argv0;
  so.writer.retention.max_runs = o.max_runs;
  so.writer.retention.max_bytes = static_cast<std::int64_t>(o.max_db_mb * 1024.0 * 1024.0);
  std::unique_ptr<store::Store> store;
  try {
    store = std::make_unique<store::Store>(o.db, so);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "octosim: cannot open the database %s: %s\n", o.db.c_str(), e.what());
    return kExitFailure;
  }
  if (!o.quiet && store->interrupted_at_open() > 0)
    std::fprintf(stderr, "octosim: %lld unfinished runs of a previous server marked interrupted\n",
                 static_cast<long long>(store->interrupted_at_open()));

  http::RunRecorder recorder(store->writer());
  engine::EngineOptions eo;
  eo.workers = o.workers;
  eo.max_queued = o.queue;
  auto runs = std::make_unique<engine::RunManager>(eo, &recorder);

  http::ServiceOptions svc;
  svc.version = OCTOSIM_VERSION;
  svc.git_commit = OCTOSIM_GIT_COMMIT;
  svc.run_rate = o.run_rate;
  svc.run_burst = o.run_burst;
  svc.token = o.token;
  svc.allow_origins = o.allow_origins;
  svc.web_root = o.web;
  http::ServerMetrics metrics;
  http::Api api(svc, *runs, *store, metrics);

  http::ServerOptions hs;
  hs.host = o.host;
  hs.port = static_cast<std::uint16_t>(o.port);
  hs.io_threads = o.io_threads;
  hs.max_ws_clients = o.max_ws_clients;
  auto server = std::make_unique<http::Server>(hs, api);
  try {
    server->start();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "octosim: %s\n", e.what());
    server.reset();
    runs->shutdown();
    return kExitFailure;
  }
  if (!o.quiet) {
    std::fprintf(stderr, "octosim %s (%s) serving http://%s:%u/ (db %s, web %s%s)\n", OCTOSIM_VERSION,
                 OCTOSIM_GIT_COMMIT, o.host.c_str(), static_cast<unsigned>(server->port()), o.db.c_str(),
                 o.web.c_str(), fs::is_directory(o.web) ? "" : ": missing, placeholder page");
    std::fflush(stderr);
  }
  server->wait_for_stop_signal();
  if (!o.quiet) std::fprintf(stderr, "octosim: stopping\n");
  // Order: no new requests, viewers told "going away", live runs end as interrupted (recorded
  // through the writer), the writer drained, then everything goes.
  server->stop(std::chrono::milliseconds(1000));
  runs->shutdown();
  store->writer().flush();
  server.reset();
  runs.reset();
  store.reset();
  return kExitOk;
}

CLI::App* add_openapi_command(CLI::App& app) {
  return app.add_subcommand("openapi", "print the OpenAPI 3.1 description of the server (JSON, valid YAML)");
}

int cmd_openapi() {
  std::cout << http::openapi_document(OCTOSIM_VERSION).dump(2) << "\n";
  return kExitOk;
}

}  // namespace octosim::app
