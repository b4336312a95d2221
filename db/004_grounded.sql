-- A run or a sweep flight can end `grounded` (issue 24): resting on the ground with the
-- reference above it, an outcome of its own rather than `completed`. SQLite cannot change a
-- CHECK in place, so both tables are rebuilt with the wider list and their rows copied.
-- This is SQLite's documented 12-step table rebuild: store::Database::migrate applies migrations
-- with foreign keys off (dropping the old runs cascades to nothing) and checks them before
-- committing; the children (metrics, telemetry_chunks, events, sweep_flights) reference the
-- name `runs`, which the new table takes.

CREATE TABLE runs_004 (
  id              TEXT PRIMARY KEY NOT NULL,
  name            TEXT NOT NULL DEFAULT '',
  scenario        TEXT NOT NULL DEFAULT '',
  controller      TEXT NOT NULL DEFAULT '',
  status          TEXT NOT NULL DEFAULT 'queued'
                  CHECK (status IN ('queued', 'running', 'completed', 'diverged', 'grounded',
                                    'cancelled', 'failed', 'interrupted')),
  config_json     TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(config_json)),
  created_at      REAL NOT NULL,
  started_at      REAL,
  finished_at     REAL,
  progress        REAL NOT NULL DEFAULT 0 CHECK (progress >= 0 AND progress <= 1),
  sim_time        REAL NOT NULL DEFAULT 0,
  error           TEXT,
  version         TEXT NOT NULL DEFAULT '',
  git_commit      TEXT NOT NULL DEFAULT '',
  config_hash     TEXT NOT NULL DEFAULT '',
  columns_json    TEXT NOT NULL DEFAULT '[]' CHECK (json_valid(columns_json)),
  telemetry_rows  INTEGER NOT NULL DEFAULT 0,
  telemetry_bytes INTEGER NOT NULL DEFAULT 0,
  owner_id        TEXT NOT NULL DEFAULT '',
  owner_name      TEXT NOT NULL DEFAULT ''
);
INSERT INTO runs_004 SELECT id, name, scenario, controller, status, config_json, created_at, started_at,
  finished_at, progress, sim_time, error, version, git_commit, config_hash, columns_json,
  telemetry_rows, telemetry_bytes, owner_id, owner_name FROM runs;
DROP TABLE runs;
ALTER TABLE runs_004 RENAME TO runs;
CREATE INDEX runs_by_status ON runs (status, id);
CREATE INDEX runs_by_owner ON runs (owner_id, id) WHERE owner_id <> '';

CREATE TABLE sweep_flights_004 (
  sweep_id         TEXT NOT NULL REFERENCES sweeps (id) ON DELETE CASCADE,
  case_index       INTEGER NOT NULL CHECK (case_index >= 0),
  controller_index INTEGER NOT NULL CHECK (controller_index >= 0),
  params_json      TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(params_json)),
  config_json      TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(config_json)),
  run_id           TEXT REFERENCES runs (id) ON DELETE SET NULL,
  status           TEXT NOT NULL CHECK (status IN ('completed', 'diverged', 'grounded', 'crashed')),
  success          INTEGER NOT NULL CHECK (success IN (0, 1)),
  sim_time         REAL NOT NULL DEFAULT 0,
  metrics_json     TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(metrics_json)),
  error            TEXT,
  PRIMARY KEY (sweep_id, case_index, controller_index)
);
INSERT INTO sweep_flights_004 SELECT sweep_id, case_index, controller_index, params_json, config_json,
  run_id, status, success, sim_time, metrics_json, error FROM sweep_flights;
DROP TABLE sweep_flights;
ALTER TABLE sweep_flights_004 RENAME TO sweep_flights;
CREATE INDEX sweep_flights_by_status ON sweep_flights (sweep_id, status, case_index, controller_index);
CREATE INDEX sweep_flights_by_run ON sweep_flights (run_id) WHERE run_id IS NOT NULL;
