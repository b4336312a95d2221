-- octosim schema, version 1. Migrations are append-only: change the schema in a new file
-- (002_....sql), never here. Applied once, in a transaction, by store::Database::open, which
-- then sets PRAGMA user_version to the file's number.

-- One row per run. id is time-sortable (store/run_id.hpp), so ORDER BY id DESC is newest first.
CREATE TABLE runs (
  id              TEXT PRIMARY KEY NOT NULL,
  name            TEXT NOT NULL DEFAULT '',
  scenario        TEXT NOT NULL DEFAULT '',
  controller      TEXT NOT NULL DEFAULT '',
  status          TEXT NOT NULL DEFAULT 'queued'
                  CHECK (status IN ('queued', 'running', 'completed', 'diverged', 'cancelled',
                                    'failed', 'interrupted')),
  config_json     TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(config_json)),
  created_at      REAL NOT NULL,              -- unix seconds
  started_at      REAL,
  finished_at     REAL,
  progress        REAL NOT NULL DEFAULT 0 CHECK (progress >= 0 AND progress <= 1),
  sim_time        REAL NOT NULL DEFAULT 0,    -- simulated seconds reached
  error           TEXT,                       -- why a run diverged, failed, was cancelled...
  version         TEXT NOT NULL DEFAULT '',   -- the build that ran it
  git_commit      TEXT NOT NULL DEFAULT '',
  config_hash     TEXT NOT NULL DEFAULT '',
  columns_json    TEXT NOT NULL DEFAULT '[]' CHECK (json_valid(columns_json)),
  telemetry_rows  INTEGER NOT NULL DEFAULT 0, -- kept equal to SUM(n_rows) of its chunks
  telemetry_bytes INTEGER NOT NULL DEFAULT 0  -- kept equal to SUM(length(data)) of its chunks
);
CREATE INDEX runs_by_status ON runs (status, id);

-- Metrics of a finished run (docs/model.md §10), written with its final status.
CREATE TABLE metrics (
  run_id       TEXT PRIMARY KEY NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  metrics_json TEXT NOT NULL CHECK (json_valid(metrics_json))
);

-- Recorded telemetry: n_rows rows of n_cols little-endian IEEE-754 doubles, row-major.
-- seq counts a run's chunks from 0; t_first/t_last are the first and last rows' t (column 0).
CREATE TABLE telemetry_chunks (
  id      INTEGER PRIMARY KEY,
  run_id  TEXT NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  seq     INTEGER NOT NULL,
  t_first REAL NOT NULL,
  t_last  REAL NOT NULL,
  n_rows  INTEGER NOT NULL CHECK (n_rows > 0),
  n_cols  INTEGER NOT NULL CHECK (n_cols > 0),
  data    BLOB NOT NULL CHECK (length(data) = n_rows * n_cols * 8),
  UNIQUE (run_id, seq)
);

-- Faults, variations, applied commands..., each with its simulation time.
CREATE TABLE events (
  id          INTEGER PRIMARY KEY,
  run_id      TEXT NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  t           REAL NOT NULL,
  kind        TEXT NOT NULL,
  detail_json TEXT NOT NULL DEFAULT '{}' CHECK (json_valid(detail_json))
);
CREATE INDEX events_by_run ON events (run_id, t, id);
