-- Owners (issue 22): in a lab class (`octosim serve --students`) each student's runs and sweeps
-- are theirs. owner_id is the student's id (32 hex digits, random, from their signed cookie) and
-- owner_name the name they gave, as it was when the run was created; '' for no owner (a run of
-- the teacher, of a server not in students mode, or of a database older than this file).
ALTER TABLE runs ADD COLUMN owner_id TEXT NOT NULL DEFAULT '';
ALTER TABLE runs ADD COLUMN owner_name TEXT NOT NULL DEFAULT '';
CREATE INDEX runs_by_owner ON runs (owner_id, id) WHERE owner_id <> '';

ALTER TABLE sweeps ADD COLUMN owner_id TEXT NOT NULL DEFAULT '';
ALTER TABLE sweeps ADD COLUMN owner_name TEXT NOT NULL DEFAULT '';

-- The server's secrets, each created once and kept, so a restart keeps what they sign valid:
-- "student-cookie" is the HMAC-SHA-256 key of the students' identity cookies (32 random bytes).
CREATE TABLE server_keys (
  name       TEXT PRIMARY KEY NOT NULL,
  key        BLOB NOT NULL CHECK (length(key) >= 16),
  created_at REAL NOT NULL  -- unix seconds
);
