#include "app/serve.hpp"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <system_error>

#include "app/commands.hpp"
#include "config/run_config_json.hpp"
#include "engine/run_manager.hpp"
#include "http/api.hpp"
#include "http/openapi.hpp"
#include "http/server.hpp"
#include "http/stream_json.hpp"
#include "identity/crypto.hpp"
#include "service/run_recorder.hpp"
#include "service/run_service.hpp"
#include "store/server_keys.hpp"
#include "store/store.hpp"

namespace octosim::app {

namespace fs = std::filesystem;

namespace {
// CLI::Range lets "nan" through (every comparison with it is false).
const CLI::Validator kFinite(
    [](std::string& text) {
      try {
        return std::isfinite(std::stod(text)) ? std::string() : "must be a finite number, got " + text;
      } catch (const std::exception&) {
        return "must be a number, got " + text;
      }
    },
    "FINITE");
}  // namespace

CLI::App* add_serve_command(CLI::App& app, ServeOptions& o) {
  auto* s = app.add_subcommand("serve", "serve the dashboard, the REST API and the WebSocket streams");
  s->add_option("--port", o.server.port, "TCP port (0: any free port)")
      ->envname("OCTOSIM_PORT")
      ->check(CLI::Range(0, 65535));
  s->add_option("--host", o.server.host, "address to listen on (0.0.0.0: every interface)")
      ->envname("OCTOSIM_HOST");
  s->add_option("--db", o.db, "SQLite database file")->envname("OCTOSIM_DB");
  s->add_option("--web", o.web, "folder of the dashboard's static files")->envname("OCTOSIM_WEB");
  s->add_option("--lessons", o.lessons, "folder of the lessons, one JSON file each (lessons/README.md)")
      ->envname("OCTOSIM_LESSONS");
  s->add_option("--workers", o.engine.workers, "simulation worker threads (0: one per core)")
      ->envname("OCTOSIM_WORKERS")
      ->check(CLI::Range(0, 256));
  s->add_option(
       "--cpu-budget", o.engine.cpu_budget,
       "cores the paced runs may claim in all (0: " + config::shortest(engine::EngineOptions::kUtilisation) +
           " x workers); a paced run claims pace x its kind's measured CPU per simulated second")
      ->envname("OCTOSIM_CPU_BUDGET")
      ->check(kFinite & CLI::Range(0.0, 4096.0));
  s->add_option(
       "--run-cost", o.engine.run_cost,
       "CPU-seconds per simulated second (at dt_control 1 ms) a paced run of a kind not yet measured "
       "is taken to cost")
      ->envname("OCTOSIM_RUN_COST")
      ->check(kFinite & CLI::Range(1e-6, 1000.0));
  s->add_option("--run-rate", o.api.run_rate, "runs created per second per client address (0: no limit)")
      ->envname("OCTOSIM_RUN_RATE")
      ->check(CLI::Range(0.0, 1e6));
  s->add_option("--run-burst", o.api.run_burst, "runs a client may create at once before --run-rate applies")
      ->envname("OCTOSIM_RUN_BURST")
      ->check(CLI::Range(1.0, 1e6));
  s->add_option("--allow-origin", o.api.allow_origins, "another origin allowed to use the API from a browser")
      ->envname("OCTOSIM_ALLOW_ORIGIN")
      ->delimiter(',');
  s->add_option("--token", o.api.token,
                "secret: creating, changing and deleting need Authorization: Bearer SECRET")
      ->envname("OCTOSIM_TOKEN");
  s->add_flag("--students", o.api.students,
              "a lab class: each student names themself once and owns their runs (needs --token, the "
              "teacher's)")
      ->envname("OCTOSIM_STUDENTS");
  s->add_option("--student-live-runs", o.api.student_live_runs,
                "with --students: runs a student may have live (queued or flying) at once (0: no limit)")
      ->envname("OCTOSIM_STUDENT_LIVE_RUNS")
      ->check(CLI::Range(0, 10000));
  s->add_option("--student-runs-per-minute", o.api.student_runs_per_minute,
                "with --students: runs a student may create per minute (0: no limit)")
      ->envname("OCTOSIM_STUDENT_RUNS_PER_MINUTE")
      ->check(CLI::Range(0, 100000));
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
  s->add_option("--queue", o.engine.max_queued,
                "runs that may wait to start (past the CPU budget or the batch slots) before POST /api/runs "
                "answers 503")
      ->envname("OCTOSIM_QUEUE")
      ->check(CLI::Range(0, 100000));
  s->add_option("--io-threads", o.server.io_threads, "threads serving HTTP and WebSocket")
      ->envname("OCTOSIM_IO_THREADS")
      ->check(CLI::Range(1, 64));
  s->add_option("--max-ws-clients", o.server.max_ws_clients, "WebSocket viewers at once")
      ->envname("OCTOSIM_MAX_WS_CLIENTS")
      ->check(CLI::Range(1, 100000));
  s->add_option("--max-sweep-cases", o.sweeps.max_cases, "cases a sweep may have at most (POST /api/sweeps)")
      ->envname("OCTOSIM_MAX_SWEEP_CASES")
      ->check(CLI::Range(static_cast<std::int64_t>(1), sweep::kHardMaxCases));
  s->add_option("--sweep-queue", o.sweeps.max_queued, "sweeps that may wait behind the one flying")
      ->envname("OCTOSIM_SWEEP_QUEUE")
      ->check(CLI::Range(0, 10000));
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
  (void)argv0;
  if (o.api.token.find_first_of(" \t\r\n") != std::string::npos) {
    std::fprintf(stderr, "octosim: bad argument: --token must not contain whitespace\n");
    return kExitBadConfig;
  }
  if (o.api.students && o.api.token.empty()) {
    std::fprintf(stderr,
                 "octosim: bad argument: --students needs --token (the teacher's secret: the teacher may "
                 "do everything, students only what is theirs)\n");
    return kExitBadConfig;
  }
  store::StoreOptions so;
  so.migrations_dir = find_migrations(o);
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

  // Wiring, bottom up: store ← recorder ← engine ← service ← API ← server.
  service::RunRecorder recorder(store->writer());
  http::JsonStreamEncoder encoder;
  auto runs = std::make_unique<engine::RunManager>(o.engine, encoder, &recorder);
  service::ServiceOptions svc = o.service;
  svc.version = OCTOSIM_VERSION;
  svc.git_commit = OCTOSIM_GIT_COMMIT;
  svc.history_rows = o.engine.history_rows;
  auto service = std::make_unique<service::RunService>(svc, *runs, *store, recorder);
  // Sweeps fly on the engine's workers, as many flights at once as it has workers.
  service::SweepServiceOptions swo = o.sweeps;
  swo.workers = runs->stats().workers;
  swo.version = OCTOSIM_VERSION;
  swo.git_commit = OCTOSIM_GIT_COMMIT;
  swo.migrations_dir = so.migrations_dir;
  swo.import_dir = fs::path(o.db).parent_path().empty() ? fs::path(".") : fs::path(o.db).parent_path();
  auto sweeps = std::make_unique<service::SweepService>(swo, *runs, *store);
  sweeps->start();
  http::ApiOptions ao = o.api;
  ao.web_root = o.web;
  ao.lessons_dir = o.lessons;
  if (ao.students) {
    try {
      ao.student_key = store->writer()
                           .submit([](store::RunRepository& repo) {
                             return store::server_key(
                                 repo.database(), "student-cookie", [] { return identity::random_bytes(32); },
                                 store::unix_now());
                           })
                           .get();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "octosim: cannot read or make the students' key in %s: %s\n", o.db.c_str(),
                   e.what());
      sweeps->stop();
      runs->shutdown();
      return kExitFailure;
    }
  }
  http::ServerMetrics metrics;
  auto api = std::make_unique<http::Api>(ao, *service, metrics, OCTOSIM_VERSION, sweeps.get());
  // A broken lesson is left out and said here (and in GET /api/lessons), never fatal: the class
  // goes on with the others.
  for (const auto& p : api->lessons().problems)
    std::fprintf(stderr, "octosim: lesson left out: %s\n", p.message().c_str());
  auto server = std::make_unique<http::Server>(o.server, *api);
  try {
    server->start();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "octosim: %s\n", e.what());
    server.reset();
    sweeps->stop();
    runs->shutdown();
    return kExitFailure;
  }
  if (!o.quiet) {
    std::fprintf(stderr, "octosim %s (%s) serving http://%s:%u/ (db %s, web %s%s, %zu lessons from %s%s)\n",
                 OCTOSIM_VERSION, OCTOSIM_GIT_COMMIT, o.server.host.c_str(),
                 static_cast<unsigned>(server->port()), o.db.c_str(), o.web.c_str(),
                 fs::is_directory(o.web) ? "" : ": missing, placeholder page", api->lessons().lessons.size(),
                 o.lessons.c_str(), fs::is_directory(o.lessons) ? "" : ": missing");
    std::fflush(stderr);
  }
  server->wait_for_stop_signal();
  if (!o.quiet) std::fprintf(stderr, "octosim: stopping\n");
  // Order: no new requests, viewers told "going away", the sweep's flights stop, live runs end
  // as interrupted (recorded
  // through the writer), the service's work done, the writer drained, then everything goes.
  server->stop(std::chrono::milliseconds(1000));
  sweeps->stop();  // the sweep in the air goes back to queued: it resumes at the next start
  runs->shutdown();
  service.reset();
  store->writer().flush();
  server.reset();
  api.reset();
  sweeps.reset();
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
