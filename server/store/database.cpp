#include "store/database.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace octosim::store {

namespace {

[[noreturn]] void throw_sqlite(sqlite3* db, int rc, const std::string& what) {
  const char* msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  throw StoreError(rc, what + ": " + (msg ? msg : "unknown error") + " (" + std::to_string(rc) + ")");
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StoreError(-1, "cannot read migration " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool is_memory(const std::filesystem::path& path) {
  const std::string s = path.string();
  return s.empty() || s == ":memory:" || s.starts_with("file::memory:");
}

sqlite3* open_connection(const std::filesystem::path& path, int flags, const OpenOptions& options) {
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.string().c_str(), &db, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close(db);
    throw StoreError(rc, "cannot open database " + path.string() + ": " + msg);
  }
  sqlite3_extended_result_codes(db, 1);
  sqlite3_busy_timeout(db, options.busy_timeout_ms);
  return db;
}

}  // namespace

std::filesystem::path source_migrations_dir() {
#ifdef OCTOSIM_DB_DIR
  return OCTOSIM_DB_DIR;
#else
  return "db";
#endif
}

std::filesystem::path find_migrations_dir() {
  if (const char* env = std::getenv("OCTOSIM_MIGRATIONS"); env && *env) return env;
  auto has_init = [](const std::filesystem::path& dir) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) return false;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec))
      if (e.path().filename().string().starts_with("001_") && e.path().extension() == ".sql") return true;
    return false;
  };
  std::vector<std::filesystem::path> candidates = {"db"};
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto bin = exe.parent_path();
    candidates.insert(candidates.end(),
                      {bin / "db", bin / ".." / "db", bin / ".." / "share" / "octosim" / "db"});
  }
  candidates.push_back(source_migrations_dir());
  for (const auto& c : candidates)
    if (has_init(c)) return c.lexically_normal();
  return source_migrations_dir();
}

std::vector<Migration> list_migrations(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw StoreError(-1, "no migrations folder " + dir.string());
  std::vector<Migration> out;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    if (!name.ends_with(".sql")) continue;
    int n = 0;
    const auto [end, err] = std::from_chars(name.data(), name.data() + name.size(), n);
    if (err != std::errc() || end == name.data() || *end != '_' || n <= 0) continue;  // not N_*.sql
    out.push_back({n, entry.path()});
  }
  std::sort(out.begin(), out.end(),
            [](const Migration& a, const Migration& b) { return a.version < b.version; });
  for (std::size_t i = 1; i < out.size(); ++i)
    if (out[i].version == out[i - 1].version)
      throw StoreError(-1, "two migrations numbered " + std::to_string(out[i].version) + ": " +
                               out[i - 1].path.filename().string() + ", " + out[i].path.filename().string());
  if (out.empty()) throw StoreError(-1, "no N_*.sql migrations in " + dir.string());
  return out;
}

// --- Database ---------------------------------------------------------------------------------

Database Database::open(const std::filesystem::path& path, const std::filesystem::path& migrations_dir,
                        const OpenOptions& options) {
  if (options.read_only) return open_reader(path, options);
  if (!is_memory(path) && path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  Database db(open_connection(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, options), path);
  // auto_vacuum can only be chosen before the first table exists.
  if (db.query_int("PRAGMA page_count").value_or(0) == 0) db.exec("PRAGMA auto_vacuum = INCREMENTAL");
  const std::string mode = db.query_text("PRAGMA journal_mode = WAL").value_or("");
  if (mode != "wal" && !is_memory(path))
    throw StoreError(-1, "cannot set WAL mode on " + path.string() + ": " + mode);
  // Migrations run with foreign keys off, as SQLite's table rebuild needs (a DROP of the old table
  // would cascade to its children otherwise); migrate() checks them before each commit.
  db.exec("PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = OFF; PRAGMA journal_size_limit = 67108864");
  db.migrate(migrations_dir);
  db.exec("PRAGMA foreign_keys = ON");
  return db;
}

Database Database::open_reader(const std::filesystem::path& path, const OpenOptions& options) {
  Database db(open_connection(path, SQLITE_OPEN_READWRITE, options), path);
  db.exec("PRAGMA foreign_keys = ON; PRAGMA query_only = ON");
  if (db.user_version() <= 0) throw StoreError(-1, "database " + path.string() + " has no schema");
  return db;
}

void Database::migrate(const std::filesystem::path& migrations_dir) {
  const std::vector<Migration> migrations = list_migrations(migrations_dir);
  const int newest = migrations.back().version;
  if (user_version() > newest)
    throw StoreError(-1, "database " + path_.string() + " has schema version " +
                             std::to_string(user_version()) + ", newer than this build's " +
                             std::to_string(newest));
  for (const Migration& m : migrations) {
    if (m.version <= user_version()) continue;  // cheap check outside the lock
    const std::string sql = read_file(m.path);
    Transaction tx(*this);
    if (user_version() >= m.version) continue;  // another process applied it meanwhile
    try {
      exec(sql.c_str());
    } catch (const StoreError& e) {
      throw StoreError(e.code(), "migration " + m.path.filename().string() + ": " + e.what());
    }
    if (query_text("PRAGMA foreign_key_check"))
      throw StoreError(-1, "migration " + m.path.filename().string() + " leaves a broken foreign key");
    // PRAGMA takes no parameters; the value is an integer parsed from the file name.
    exec(("PRAGMA user_version = " + std::to_string(m.version)).c_str());
    tx.commit();
  }
}

Database::Database(Database&& other) noexcept
    : db_(other.db_), path_(std::move(other.path_)), cache_(std::move(other.cache_)) {
  other.db_ = nullptr;
}

Database& Database::operator=(Database&& other) noexcept {
  if (this != &other) {
    close();
    db_ = other.db_;
    path_ = std::move(other.path_);
    cache_ = std::move(other.cache_);
    other.db_ = nullptr;
  }
  return *this;
}

Database::~Database() {
  close();
}

void Database::close() noexcept {
  cache_.clear();  // finalize statements before closing
  if (db_) sqlite3_close_v2(db_);
  db_ = nullptr;
}

void Database::StmtDeleter::operator()(sqlite3_stmt* s) const noexcept {
  sqlite3_finalize(s);
}

void Database::exec(const char* sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    std::string msg = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    throw StoreError(rc, msg + " (" + std::to_string(rc) + ")");
  }
}

Statement Database::prepare(std::string_view sql) {
  auto it = cache_.find(std::string(sql));
  if (it != cache_.end() && !it->second->in_use) {
    it->second->in_use = true;
    return Statement(*this, it->second->stmt.get(), &it->second->in_use);
  }
  sqlite3_stmt* stmt = nullptr;
  const bool cache = it == cache_.end();
  const int rc = sqlite3_prepare_v3(db_, sql.data(), static_cast<int>(sql.size()),
                                    cache ? SQLITE_PREPARE_PERSISTENT : 0, &stmt, nullptr);
  if (rc != SQLITE_OK) throw_sqlite(db_, rc, "cannot prepare `" + std::string(sql) + "`");
  if (!cache) return Statement(*this, stmt, nullptr);  // the cached one is busy: a private copy
  auto entry = std::make_unique<Cached>();
  entry->stmt.reset(stmt);
  entry->in_use = true;
  bool* flag = &entry->in_use;
  cache_.emplace(std::string(sql), std::move(entry));
  return Statement(*this, stmt, flag);
}

std::optional<std::int64_t> Database::query_int(const char* sql) {
  Statement s = prepare(sql);
  if (!s.step() || s.is_null(0)) return std::nullopt;
  return s.column_int(0);
}

std::optional<std::string> Database::query_text(const char* sql) {
  Statement s = prepare(sql);
  if (!s.step() || s.is_null(0)) return std::nullopt;
  return s.column_text(0);
}

int Database::user_version() {
  return static_cast<int>(query_int("PRAGMA user_version").value_or(0));
}

bool Database::in_autocommit() const {
  return sqlite3_get_autocommit(db_) != 0;
}

std::int64_t Database::changes() const {
  return sqlite3_changes64(db_);
}

std::string Database::integrity_check() {
  std::string out;
  Statement s = prepare("PRAGMA integrity_check");
  while (s.step()) out += (out.empty() ? "" : "\n") + s.column_text(0);
  return out;
}

std::int64_t Database::used_bytes() {
  const std::int64_t pages = query_int("PRAGMA page_count").value_or(0);
  const std::int64_t free_pages = query_int("PRAGMA freelist_count").value_or(0);
  return (pages - free_pages) * query_int("PRAGMA page_size").value_or(4096);
}

void Database::compact() {
  if (query_int("PRAGMA auto_vacuum").value_or(0) == 2) exec("PRAGMA incremental_vacuum");
  exec("PRAGMA wal_checkpoint(PASSIVE)");
}

// --- Statement --------------------------------------------------------------------------------

Statement::~Statement() {
  if (!stmt_) return;
  if (in_use_) {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
    *in_use_ = false;
  } else {
    sqlite3_finalize(stmt_);
  }
}

void Statement::fail(int rc, const char* what) const {
  const char* sql = sqlite3_sql(stmt_);
  throw_sqlite(db_->handle(), rc, std::string(what) + " `" + (sql ? sql : "") + "`");
}

Statement& Statement::bind(int i, double v) {
  if (const int rc = sqlite3_bind_double(stmt_, i, v); rc != SQLITE_OK) fail(rc, "bind");
  return *this;
}

Statement& Statement::bind(int i, std::int64_t v) {
  if (const int rc = sqlite3_bind_int64(stmt_, i, v); rc != SQLITE_OK) fail(rc, "bind");
  return *this;
}

Statement& Statement::bind(int i, std::string_view v) {
  if (const int rc = sqlite3_bind_text64(stmt_, i, v.data(), v.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
      rc != SQLITE_OK)
    fail(rc, "bind");
  return *this;
}

Statement& Statement::bind(int i, std::span<const std::byte> blob) {
  // A zero-length blob must still be a blob, not NULL: give SQLite a non-null pointer.
  static const std::byte kEmpty{};
  const void* p = blob.empty() ? &kEmpty : blob.data();
  if (const int rc = sqlite3_bind_blob64(stmt_, i, p, blob.size(), SQLITE_TRANSIENT); rc != SQLITE_OK)
    fail(rc, "bind");
  return *this;
}

Statement& Statement::bind_null(int i) {
  if (const int rc = sqlite3_bind_null(stmt_, i); rc != SQLITE_OK) fail(rc, "bind");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(rc, "cannot run");
}

void Statement::run() {
  while (step()) {
  }
}

bool Statement::is_null(int col) const {
  return sqlite3_column_type(stmt_, col) == SQLITE_NULL;
}

double Statement::column_double(int col) const {
  return sqlite3_column_double(stmt_, col);
}

std::int64_t Statement::column_int(int col) const {
  return sqlite3_column_int64(stmt_, col);
}

std::string Statement::column_text(int col) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col))) : std::string();
}

std::optional<std::string> Statement::column_text_or_null(int col) const {
  if (is_null(col)) return std::nullopt;
  return column_text(col);
}

std::optional<double> Statement::column_double_or_null(int col) const {
  if (is_null(col)) return std::nullopt;
  return column_double(col);
}

std::span<const std::byte> Statement::column_blob(int col) const {
  const void* p = sqlite3_column_blob(stmt_, col);
  const int n = sqlite3_column_bytes(stmt_, col);
  if (!p || n <= 0) return {};
  return {static_cast<const std::byte*>(p), static_cast<std::size_t>(n)};
}

// --- Transactions -----------------------------------------------------------------------------

Transaction::Transaction(Database& db) : db_(db), nested_(!db.in_autocommit()) {
  db_.exec(nested_ ? "SAVEPOINT octosim_tx" : "BEGIN IMMEDIATE");
}

Transaction::~Transaction() {
  if (done_) return;
  try {
    db_.exec(nested_ ? "ROLLBACK TO octosim_tx; RELEASE octosim_tx" : "ROLLBACK");
  } catch (...) {
    // SQLite may already have rolled back (e.g. after SQLITE_FULL): nothing left to undo.
  }
}

void Transaction::commit() {
  db_.exec(nested_ ? "RELEASE octosim_tx" : "COMMIT");
  done_ = true;
}

ReadTransaction::ReadTransaction(Database& db) : db_(db), owned_(db.in_autocommit()) {
  if (owned_) db_.exec("BEGIN");
}

ReadTransaction::~ReadTransaction() {
  if (!owned_) return;
  try {
    db_.exec("COMMIT");
  } catch (...) {
    try {
      db_.exec("ROLLBACK");
    } catch (...) {
    }
  }
}

}  // namespace octosim::store
