// db/004_grounded.sql rebuilds runs and sweep_flights to allow `grounded`: a database of schema 3
// keeps every row and every child row, and the cascades still hold afterwards.
#include <gtest/gtest.h>

#include "store/database.hpp"
#include "store_test_util.hpp"

namespace octosim::store {
namespace {

using testing::TempDir;

std::int64_t count(Database& db, const char* sql) {
  return db.query_int(sql).value_or(-1);
}

TEST(GroundedMigrationTest, ASchemaThreeDatabaseKeepsItsRowsAndTakesGrounded) {
  TempDir dir;
  const std::filesystem::path old_migrations = dir / "db3";
  std::filesystem::create_directories(old_migrations);
  for (const char* f : {"001_init.sql", "002_sweeps.sql", "003_owners.sql"})
    std::filesystem::copy_file(source_migrations_dir() / f, old_migrations / f);
  const std::filesystem::path path = dir / "octosim.db";
  {
    Database db = Database::open(path, old_migrations);
    ASSERT_EQ(db.user_version(), 3);
    db.exec(
        "INSERT INTO runs (id, created_at, status, owner_id) VALUES ('a', 1, 'diverged', 'me');"
        "INSERT INTO metrics VALUES ('a', '{}');"
        "INSERT INTO events (run_id, t, kind) VALUES ('a', 0, 'fault');"
        "INSERT INTO telemetry_chunks (run_id, seq, t_first, t_last, n_rows, n_cols, data) "
        "  VALUES ('a', 0, 0, 0, 1, 1, zeroblob(8));"
        "INSERT INTO sweeps (id, spec_json, spec_hash, created_at, n_cases, n_flights, shard_flights) "
        "  VALUES ('s', '{}', 'h', 1, 1, 1, 1);"
        "INSERT INTO sweep_flights (sweep_id, case_index, controller_index, run_id, status, success) "
        "  VALUES ('s', 0, 0, 'a', 'diverged', 0);");
    EXPECT_THROW(db.exec("INSERT INTO runs (id, created_at, status) VALUES ('b', 1, 'grounded')"),
                 StoreError);
  }
  Database db = Database::open(path, source_migrations_dir());
  EXPECT_EQ(db.user_version(), list_migrations(source_migrations_dir()).back().version);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM runs WHERE id = 'a' AND status = 'diverged' AND owner_id = 'me'"),
            1);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM metrics"), 1);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM events"), 1);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM telemetry_chunks"), 1);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM sweep_flights WHERE run_id = 'a'"), 1);
  db.exec("INSERT INTO runs (id, created_at, status) VALUES ('b', 1, 'grounded')");
  db.exec(
      "INSERT INTO sweep_flights (sweep_id, case_index, controller_index, status, success) "
      "VALUES ('s', 1, 0, 'grounded', 0)");
  EXPECT_THROW(db.exec("INSERT INTO runs (id, created_at, status) VALUES ('c', 1, 'landed')"), StoreError);
  // Foreign keys are on again and point at the new runs: deleting a run cascades as before.
  EXPECT_EQ(count(db, "PRAGMA foreign_keys"), 1);
  db.exec("DELETE FROM runs WHERE id = 'a'");
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM metrics"), 0);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM events"), 0);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM telemetry_chunks"), 0);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM sweep_flights WHERE case_index = 0 AND run_id IS NULL"), 1);
  EXPECT_EQ(count(db,
                  "SELECT COUNT(*) FROM sqlite_master WHERE name IN ('runs_by_status', 'runs_by_owner', "
                  "'sweep_flights_by_status', 'sweep_flights_by_run')"),
            4);
}

}  // namespace
}  // namespace octosim::store
