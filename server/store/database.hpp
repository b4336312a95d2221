#pragma once
/// One SQLite connection, its prepared statements and the schema migrations of `db/`.
///
/// A `Database` is used by one thread at a time (connections are opened SQLITE_OPEN_NOMUTEX).
/// The process has one writer connection (on `StoreWriter`'s thread) and any number of
/// read-only ones (`ReaderPool`); WAL mode lets readers run while the writer commits.
/// Values only ever reach SQL through bound parameters.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace octosim::store {

/// A failed SQLite call: `code()` is the extended result code (SQLITE_BUSY, ...), or -1 for a
/// store-level failure (bad migration file, corrupt chunk...).
class StoreError : public std::runtime_error {
 public:
  StoreError(int code, const std::string& what) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

struct OpenOptions {
  int busy_timeout_ms = 5000;
  bool read_only = false;  // a reader: PRAGMA query_only, no migrations
};

/// The `db/` folder of the source tree this library was built from (tests, development runs).
std::filesystem::path source_migrations_dir();
/// Where the migrations are at run time: $OCTOSIM_MIGRATIONS if set, else the first folder
/// holding a 001_*.sql of: ./db, <executable's folder>/db, <executable's folder>/../db,
/// <executable's folder>/../share/octosim/db, source_migrations_dir(). Falls back to the last.
std::filesystem::path find_migrations_dir();

/// A migration file `N_name.sql` of the migrations folder.
struct Migration {
  int version = 0;  // N
  std::filesystem::path path;
};
/// The `N_*.sql` files of `dir`, by N. Throws StoreError on a duplicate N or a missing folder.
std::vector<Migration> list_migrations(const std::filesystem::path& dir);

class Statement;

class Database {
 public:
  /// Opens (creating it and its parent folder if missing) the database at `path`, sets
  /// WAL mode, synchronous=NORMAL, foreign_keys=ON, busy_timeout, incremental auto-vacuum (new
  /// files), then applies each migration of `migrations_dir` newer than PRAGMA user_version,
  /// each in its own transaction that also sets user_version. Throws StoreError.
  static Database open(const std::filesystem::path& path, const std::filesystem::path& migrations_dir,
                       const OpenOptions& options = {});
  /// Opens an existing, migrated database for reading only.
  static Database open_reader(const std::filesystem::path& path, const OpenOptions& options = {});

  Database(Database&& other) noexcept;
  Database& operator=(Database&& other) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  const std::filesystem::path& path() const { return path_; }
  sqlite3* handle() const { return db_; }

  /// Runs constant SQL text (one or more statements, no values). Throws StoreError.
  void exec(const char* sql);
  /// A prepared statement for `sql`, compiled once per connection and cached (sql must be a
  /// constant: it is the cache key). Reset and unbound when the returned Statement goes.
  Statement prepare(std::string_view sql);

  /// The first column of the first row of a constant query (PRAGMAs), or nullopt.
  std::optional<std::int64_t> query_int(const char* sql);
  std::optional<std::string> query_text(const char* sql);

  int user_version();
  /// True when no transaction is open (sqlite3_get_autocommit).
  bool in_autocommit() const;
  /// Rows changed by the last INSERT/UPDATE/DELETE.
  std::int64_t changes() const;

  /// PRAGMA integrity_check's answer ("ok" when sound).
  std::string integrity_check();
  /// Pages in use times page size: the database's size without its free pages [bytes].
  std::int64_t used_bytes();
  /// PRAGMA wal_checkpoint(PASSIVE) then, with incremental auto-vacuum, releases free pages.
  void compact();

 private:
  Database(sqlite3* db, std::filesystem::path path) : db_(db), path_(std::move(path)) {}
  void close() noexcept;
  void migrate(const std::filesystem::path& migrations_dir);

  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
  struct StmtDeleter {
    void operator()(sqlite3_stmt* s) const noexcept;
  };
  struct Cached {
    std::unique_ptr<sqlite3_stmt, StmtDeleter> stmt;
    bool in_use = false;
  };
  // unique_ptr keeps each entry's address stable, for the Statement's in_use flag.
  std::unordered_map<std::string, std::unique_ptr<Cached>> cache_;
  friend class Statement;
};

/// A cached prepared statement in use: bind (1-based, like SQLite), step, read columns.
/// Resets the statement and clears its bindings on destruction.
class Statement {
 public:
  /// `in_use` is the cache entry's flag, cleared on destruction; null for a statement of its
  /// own (the cached one was busy), finalized on destruction.
  Statement(Database& db, sqlite3_stmt* stmt, bool* in_use) : db_(&db), stmt_(stmt), in_use_(in_use) {}
  Statement(Statement&& other) noexcept : db_(other.db_), stmt_(other.stmt_), in_use_(other.in_use_) {
    other.stmt_ = nullptr;
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement& operator=(Statement&&) = delete;
  ~Statement();

  Statement& bind(int i, double v);
  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  Statement& bind(int i, std::string_view v);
  Statement& bind(int i, const char* v) { return bind(i, std::string_view(v)); }
  Statement& bind(int i, const std::string& v) { return bind(i, std::string_view(v)); }
  Statement& bind(int i, std::span<const std::byte> blob);
  Statement& bind_null(int i);
  template <class T>
  Statement& bind(int i, const std::optional<T>& v) {
    return v ? bind(i, *v) : bind_null(i);
  }

  /// Steps once: true while a row is available, false when done. Throws StoreError.
  bool step();
  /// Steps to the end (for statements that return no rows).
  void run();

  bool is_null(int col) const;
  double column_double(int col) const;
  std::int64_t column_int(int col) const;
  std::string column_text(int col) const;
  std::optional<std::string> column_text_or_null(int col) const;
  std::optional<double> column_double_or_null(int col) const;
  std::span<const std::byte> column_blob(int col) const;  // valid until the next step

 private:
  [[noreturn]] void fail(int rc, const char* what) const;

  Database* db_;
  sqlite3_stmt* stmt_;
  bool* in_use_;
};

/// A write transaction: BEGIN IMMEDIATE when none is open, else a SAVEPOINT nested in the
/// open one (so a repository call inside a writer batch rolls back alone). Rolls back unless
/// commit() was called.
class Transaction {
 public:
  explicit Transaction(Database& db);
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();
  void commit();

 private:
  Database& db_;
  bool nested_;
  bool done_ = false;
};

/// A read snapshot: BEGIN (deferred) ... COMMIT, so several SELECTs see one state. Nothing
/// when a transaction is already open.
class ReadTransaction {
 public:
  explicit ReadTransaction(Database& db);
  ReadTransaction(const ReadTransaction&) = delete;
  ReadTransaction& operator=(const ReadTransaction&) = delete;
  ~ReadTransaction();

 private:
  Database& db_;
  bool owned_;
};

}  // namespace octosim::store
