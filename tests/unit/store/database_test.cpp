#include "store/database.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "store/run_repository.hpp"
#include "store_test_util.hpp"

namespace octosim::store {
namespace {

using testing::TempDir;

void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

std::int64_t count(Database& db, const char* sql) {
  return db.query_int(sql).value_or(-1);
}

class DatabaseTest : public ::testing::Test {
 protected:
  TempDir dir_;
  std::filesystem::path db_path_ = dir_ / "data/sub/octosim.db";  // parents do not exist yet
};

TEST_F(DatabaseTest, OpenCreatesParentFolderAndAppliesMigrations) {
  Database db = Database::open(db_path_, source_migrations_dir());
  EXPECT_TRUE(std::filesystem::exists(db_path_));
  EXPECT_EQ(db.user_version(), list_migrations(source_migrations_dir()).back().version);
  for (const char* table : {"runs", "metrics", "telemetry_chunks", "events"}) {
    Statement s = db.prepare("SELECT COUNT(*) FROM sqlite_schema WHERE type = 'table' AND name = ?1");
    s.bind(1, table);
    ASSERT_TRUE(s.step());
    EXPECT_EQ(s.column_int(0), 1) << table;
  }
}

TEST_F(DatabaseTest, PragmasAreSet) {
  Database db = Database::open(db_path_, source_migrations_dir());
  EXPECT_EQ(db.query_text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(count(db, "PRAGMA synchronous"), 1);  // NORMAL
  EXPECT_EQ(count(db, "PRAGMA foreign_keys"), 1);
  EXPECT_EQ(count(db, "PRAGMA auto_vacuum"), 2);  // INCREMENTAL
  EXPECT_EQ(count(db, "PRAGMA busy_timeout"), OpenOptions{}.busy_timeout_ms);
}

TEST_F(DatabaseTest, ReopenIsIdempotentAndKeepsData) {
  {
    Database db = Database::open(db_path_, source_migrations_dir());
    RunRepository repo(db);
    RunRecord r;
    r.id = "keepme";
    repo.create_run(r);
  }
  for (int i = 0; i < 3; ++i) {
    Database db = Database::open(db_path_, source_migrations_dir());  // would throw if 001 re-ran
    EXPECT_EQ(db.user_version(), list_migrations(source_migrations_dir()).back().version);
    EXPECT_EQ(count(db, "SELECT COUNT(*) FROM runs WHERE id = 'keepme'"), 1);
  }
}

TEST_F(DatabaseTest, EachMigrationRunsOnceInOrder) {
  const auto mig = dir_ / "mig";
  std::filesystem::create_directories(mig);
  write_file(mig / "001_init.sql", "CREATE TABLE log (n INTEGER, v INTEGER);");
  write_file(mig / "002_more.sql", "INSERT INTO log VALUES (2, (SELECT COUNT(*) FROM log));");
  write_file(mig / "README.md", "not a migration");
  write_file(mig / "x_bad.sql", "not numbered: ignored");
  for (int i = 0; i < 3; ++i) Database::open(db_path_, mig);
  {
    Database db = Database::open(db_path_, mig);
    EXPECT_EQ(db.user_version(), 2);
    EXPECT_EQ(count(db, "SELECT COUNT(*) FROM log"), 1);
  }
  write_file(mig / "010_later.sql", "INSERT INTO log VALUES (10, (SELECT COUNT(*) FROM log));");
  Database db = Database::open(db_path_, mig);
  EXPECT_EQ(db.user_version(), 10);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM log"), 2);
  EXPECT_EQ(count(db, "SELECT v FROM log WHERE n = 10"), 1);  // ran after 002
}

TEST_F(DatabaseTest, FailingMigrationRollsBackWhole) {
  const auto mig = dir_ / "mig";
  std::filesystem::create_directories(mig);
  write_file(mig / "001_init.sql", "CREATE TABLE a (x);");
  write_file(mig / "002_broken.sql", "CREATE TABLE b (x); INSERT INTO nowhere VALUES (1);");
  try {
    Database::open(db_path_, mig);
    FAIL() << "expected StoreError";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("002_broken.sql"), std::string::npos) << e.what();
  }
  write_file(mig / "002_broken.sql", "CREATE TABLE b (x);");  // fixed: applies now
  Database db = Database::open(db_path_, mig);
  EXPECT_EQ(db.user_version(), 2);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM sqlite_schema WHERE name IN ('a', 'b')"), 2);
}

TEST_F(DatabaseTest, FailedMigrationLeavesVersionAndNoPartialTables) {
  const auto mig = dir_ / "mig";
  std::filesystem::create_directories(mig);
  write_file(mig / "001_init.sql", "CREATE TABLE a (x);");
  write_file(mig / "002_broken.sql", "CREATE TABLE b (x); SELECT nonsense(;");
  EXPECT_THROW(Database::open(db_path_, mig), StoreError);
  std::filesystem::remove(mig / "002_broken.sql");
  Database db = Database::open(db_path_, mig);
  EXPECT_EQ(db.user_version(), 1);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM sqlite_schema WHERE name = 'b'"), 0);
}

TEST_F(DatabaseTest, DuplicateMigrationNumbersAreRefused) {
  const auto mig = dir_ / "mig";
  std::filesystem::create_directories(mig);
  write_file(mig / "001_a.sql", "CREATE TABLE a (x);");
  write_file(mig / "1_b.sql", "CREATE TABLE b (x);");
  EXPECT_THROW(list_migrations(mig), StoreError);
  EXPECT_THROW(Database::open(db_path_, mig), StoreError);
  EXPECT_THROW(Database::open(db_path_, dir_ / "missing"), StoreError);
}

TEST_F(DatabaseTest, NewerSchemaIsRefused) {
  { Database::open(db_path_, source_migrations_dir()).exec("PRAGMA user_version = 999"); }
  EXPECT_THROW(Database::open(db_path_, source_migrations_dir()), StoreError);
}

TEST_F(DatabaseTest, ReaderIsQueryOnly) {
  { Database::open(db_path_, source_migrations_dir()); }
  Database reader = Database::open_reader(db_path_);
  EXPECT_EQ(count(reader, "SELECT COUNT(*) FROM runs"), 0);
  EXPECT_THROW(reader.exec("INSERT INTO runs (id, created_at) VALUES ('x', 1)"), StoreError);
  EXPECT_THROW(Database::open_reader(dir_ / "nothing.db"), StoreError);
}

TEST_F(DatabaseTest, SameStatementCanBeUsedNested) {
  Database db = Database::open(db_path_, source_migrations_dir());
  db.exec("CREATE TABLE n (v INTEGER); INSERT INTO n VALUES (1), (2), (3);");
  const char* sql = "SELECT v FROM n WHERE v >= ?1 ORDER BY v";
  std::int64_t sum = 0;
  Statement outer = db.prepare(sql);
  outer.bind(1, 1);
  while (outer.step()) {
    Statement inner = db.prepare(sql);  // the cached one is busy: a private copy
    inner.bind(1, outer.column_int(0));
    while (inner.step()) sum += inner.column_int(0);
  }
  EXPECT_EQ(sum, (1 + 2 + 3) + (2 + 3) + 3);
}

TEST_F(DatabaseTest, SavepointRollsBackAloneInsideTransaction) {
  Database db = Database::open(db_path_, source_migrations_dir());
  db.exec("CREATE TABLE n (v INTEGER)");
  {
    Transaction outer(db);
    db.exec("INSERT INTO n VALUES (1)");
    {
      Transaction inner(db);  // nested: a savepoint
      db.exec("INSERT INTO n VALUES (2)");
    }  // rolled back
    outer.commit();
  }
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM n"), 1);
  EXPECT_EQ(count(db, "SELECT v FROM n"), 1);
  EXPECT_TRUE(db.in_autocommit());
}

TEST_F(DatabaseTest, FindMigrationsDirHonoursTheEnvironment) {
  ::setenv("OCTOSIM_MIGRATIONS", "/somewhere/db", 1);
  EXPECT_EQ(find_migrations_dir(), "/somewhere/db");
  ::unsetenv("OCTOSIM_MIGRATIONS");
  // Without it, some folder with 001_init.sql (here: the source tree's db/).
  EXPECT_FALSE(list_migrations(find_migrations_dir()).empty());
}

}  // namespace
}  // namespace octosim::store
