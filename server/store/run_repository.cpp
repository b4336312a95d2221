#include "store/run_repository.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "store/run_id.hpp"
#include "store/telemetry_codec.hpp"

namespace octosim::store {

namespace {

// The columns read_run() expects, in its order. SQL below is assembled from constants only.
#define OCTOSIM_RUN_COLUMNS                                                                        \
  "r.id, r.name, r.scenario, r.controller, r.status, r.config_json, r.created_at, r.started_at, "  \
  "r.finished_at, r.progress, r.sim_time, r.error, r.version, r.git_commit, r.config_hash, "       \
  "r.columns_json, r.telemetry_rows, r.telemetry_bytes, m.metrics_json, r.owner_id, r.owner_name " \
  "FROM runs r LEFT JOIN metrics m ON m.run_id = r.id "

constexpr const char* kGetRun = "SELECT " OCTOSIM_RUN_COLUMNS "WHERE r.id = ?1";
#undef OCTOSIM_RUN_COLUMNS
// A list's first pass: ids and statuses only. They sit before config_json in the row, so SQLite
// reads no overflow page to find them.
constexpr const char* kIdsAll = "SELECT id, status FROM runs ORDER BY id DESC LIMIT ?1";
constexpr const char* kIdsAllAfter = "SELECT id, status FROM runs WHERE id < ?2 ORDER BY id DESC LIMIT ?1";
constexpr const char* kIdsStatus = "SELECT id, status FROM runs WHERE status = ?3 ORDER BY id DESC LIMIT ?1";
constexpr const char* kIdsStatusAfter =
    "SELECT id, status FROM runs WHERE status = ?3 AND id < ?2 ORDER BY id DESC LIMIT ?1";
// One owner's (runs_by_owner): ?4 the owner id.
constexpr const char* kIdsOwner = "SELECT id, status FROM runs WHERE owner_id = ?4 ORDER BY id DESC LIMIT ?1";
constexpr const char* kIdsOwnerAfter =
    "SELECT id, status FROM runs WHERE owner_id = ?4 AND id < ?2 ORDER BY id DESC LIMIT ?1";
constexpr const char* kIdsOwnerStatus =
    "SELECT id, status FROM runs WHERE owner_id = ?4 AND status = ?3 ORDER BY id DESC LIMIT ?1";
constexpr const char* kIdsOwnerStatusAfter =
    "SELECT id, status FROM runs WHERE owner_id = ?4 AND status = ?3 AND id < ?2 ORDER BY id DESC LIMIT ?1";

constexpr const char* kUnfinished = "('queued', 'running')";
constexpr const char* kOldestFinished =
    "SELECT id FROM runs WHERE status NOT IN ('queued', 'running') ORDER BY id ASC LIMIT 1";

RunStatus status_of(const std::string& s) {
  if (auto st = parse_run_status(s)) return *st;
  throw StoreError(-1, "unknown run status in database: " + s);
}

RunRecord read_run(const Statement& s, bool with_config = true, bool raw_metrics = false) {
  RunRecord r;
  r.id = s.column_text(0);
  r.name = s.column_text(1);
  r.scenario = s.column_text(2);
  r.controller = s.column_text(3);
  r.status = status_of(s.column_text(4));
  if (with_config) r.config = nlohmann::json::parse(s.column_text(5));
  r.created_at = s.column_double(6);
  r.started_at = s.column_double_or_null(7);
  r.finished_at = s.column_double_or_null(8);
  r.progress = s.column_double(9);
  r.sim_time = s.column_double(10);
  r.error = s.column_text_or_null(11);
  r.version = s.column_text(12);
  r.git_commit = s.column_text(13);
  r.config_hash = s.column_text(14);
  r.columns = nlohmann::json::parse(s.column_text(15)).get<std::vector<std::string>>();
  r.telemetry_rows = s.column_int(16);
  r.telemetry_bytes = s.column_int(17);
  r.owner_id = s.column_text(19);
  r.owner_name = s.column_text(20);
  if (auto m = s.column_text_or_null(18)) {
    if (raw_metrics)
      r.metrics_text = std::move(*m);
    else
      r.metrics = nlohmann::json::parse(*m);
  }
  return r;
}

void check_chunk(const TelemetryChunk& chunk) {
  if (chunk.n_cols <= 0) throw std::invalid_argument("telemetry chunk: n_cols must be > 0");
  if (chunk.data.empty()) throw std::invalid_argument("telemetry chunk: no rows");
  if (chunk.data.size() % static_cast<std::size_t>(chunk.n_cols) != 0)
    throw std::invalid_argument("telemetry chunk: " + std::to_string(chunk.data.size()) +
                                " values are not whole rows of " + std::to_string(chunk.n_cols));
  double prev = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < chunk.n_rows(); ++i) {
    const double t = chunk.row(i)[0];
    if (!std::isfinite(t) || t < prev)
      throw std::invalid_argument("telemetry chunk: t must be finite and non-decreasing, row " +
                                  std::to_string(i));
    prev = t;
  }
}

// The state of a run that a write depends on; nullopt when it does not exist.
struct RunState {
  RunStatus status;
  std::size_t n_columns;  // 0 = not declared
};

std::optional<RunState> run_state(Database& db, const std::string& run_id) {
  Statement s = db.prepare("SELECT status, json_array_length(columns_json) FROM runs WHERE id = ?1");
  s.bind(1, run_id);
  if (!s.step()) return std::nullopt;
  return RunState{status_of(s.column_text(0)), static_cast<std::size_t>(s.column_int(1))};
}

// Appends a checked chunk after the run's last one; the caller holds a transaction.
std::int64_t insert_chunk(Database& db, const std::string& run_id, const RunState& state,
                          const TelemetryChunk& chunk) {
  if (state.n_columns != 0 && state.n_columns != static_cast<std::size_t>(chunk.n_cols))
    throw std::invalid_argument("telemetry chunk: " + std::to_string(chunk.n_cols) +
                                " columns, the run has " + std::to_string(state.n_columns));
  std::int64_t seq = 0;
  {
    Statement last = db.prepare(
        "SELECT seq, n_cols, t_last FROM telemetry_chunks WHERE run_id = ?1 ORDER BY seq DESC LIMIT 1");
    last.bind(1, run_id);
    if (last.step()) {
      seq = last.column_int(0) + 1;
      if (last.column_int(1) != chunk.n_cols)
        throw std::invalid_argument("telemetry chunk: " + std::to_string(chunk.n_cols) +
                                    " columns, earlier chunks have " + std::to_string(last.column_int(1)));
      if (chunk.row(0)[0] < last.column_double(2))
        throw std::invalid_argument("telemetry chunk: starts before the previous chunk ends");
    }
  }
  const std::vector<std::byte> blob = encode_doubles(chunk.data);
  const auto n_rows = static_cast<std::int64_t>(chunk.n_rows());
  Statement ins = db.prepare(
      "INSERT INTO telemetry_chunks (run_id, seq, t_first, t_last, n_rows, n_cols, data) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
  ins.bind(1, run_id)
      .bind(2, seq)
      .bind(3, chunk.row(0)[0])
      .bind(4, chunk.row(chunk.n_rows() - 1)[0])
      .bind(5, n_rows)
      .bind(6, chunk.n_cols)
      .bind(7, std::span<const std::byte>(blob))
      .run();
  Statement upd = db.prepare(
      "UPDATE runs SET telemetry_rows = telemetry_rows + ?2, telemetry_bytes = telemetry_bytes + ?3 "
      "WHERE id = ?1");
  upd.bind(1, run_id).bind(2, n_rows).bind(3, static_cast<std::int64_t>(blob.size())).run();
  return seq;
}

}  // namespace

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string config_hash(const nlohmann::json& config) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64
  for (unsigned char c : config.dump()) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string RunRepository::create_run(RunRecord run) {
  if (run.id.empty()) run.id = new_run_id();
  if (run.created_at <= 0.0) run.created_at = clock_();
  if (run.config_hash.empty()) run.config_hash = config_hash(run.config);
  Transaction tx(db_);
  Statement s = db_.prepare(
      "INSERT INTO runs (id, name, scenario, controller, status, config_json, created_at, started_at, "
      "finished_at, progress, sim_time, error, version, git_commit, config_hash, columns_json, owner_id, "
      "owner_name) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18)");
  s.bind(1, run.id)
      .bind(2, run.name)
      .bind(3, run.scenario)
      .bind(4, run.controller)
      .bind(5, to_string(run.status))
      .bind(6, run.config.dump())
      .bind(7, run.created_at)
      .bind(8, run.started_at)
      .bind(9, run.finished_at)
      .bind(10, std::clamp(std::isfinite(run.progress) ? run.progress : 0.0, 0.0, 1.0))
      .bind(11, run.sim_time)
      .bind(12, run.error)
      .bind(13, run.version)
      .bind(14, run.git_commit)
      .bind(15, run.config_hash)
      .bind(16, nlohmann::json(run.columns).dump())
      .bind(17, run.owner_id)
      .bind(18, run.owner_name)
      .run();
  tx.commit();
  return run.id;
}

bool RunRepository::mark_running(const std::string& run_id) {
  Statement s =
      db_.prepare("UPDATE runs SET status = 'running', started_at = ?2 WHERE id = ?1 AND status = 'queued'");
  s.bind(1, run_id).bind(2, clock_()).run();
  return db_.changes() == 1;
}

bool RunRepository::update_progress(const std::string& run_id, double progress, double sim_time) {
  Statement s =
      db_.prepare("UPDATE runs SET progress = ?2, sim_time = ?3 WHERE id = ?1 AND status = 'running'");
  s.bind(1, run_id)
      .bind(2, std::clamp(std::isfinite(progress) ? progress : 0.0, 0.0, 1.0))
      .bind(3, sim_time)
      .run();
  return db_.changes() == 1;
}

std::optional<std::int64_t> RunRepository::append_telemetry(const std::string& run_id,
                                                            const TelemetryChunk& chunk) {
  check_chunk(chunk);
  Transaction tx(db_);
  const auto state = run_state(db_, run_id);
  if (!state || is_finished(state->status)) return std::nullopt;
  const std::int64_t seq = insert_chunk(db_, run_id, *state, chunk);
  tx.commit();
  return seq;
}

bool RunRepository::add_event(const std::string& run_id, const EventRecord& event) {
  Transaction tx(db_);
  if (!run_state(db_, run_id)) return false;
  Statement s = db_.prepare("INSERT INTO events (run_id, t, kind, detail_json) VALUES (?1, ?2, ?3, ?4)");
  s.bind(1, run_id).bind(2, event.t).bind(3, event.kind).bind(4, event.detail.dump()).run();
  tx.commit();
  return true;
}

bool RunRepository::finish_run(const std::string& run_id, const RunFinish& finish) {
  if (!is_finished(finish.status))
    throw std::invalid_argument(std::string("finish_run: ") + to_string(finish.status) +
                                " is not a final status");
  if (!finish.final_chunk.empty()) check_chunk(finish.final_chunk);
  Transaction tx(db_);
  const auto state = run_state(db_, run_id);
  if (!state || is_finished(state->status)) return false;
  if (!finish.final_chunk.empty()) insert_chunk(db_, run_id, *state, finish.final_chunk);
  if (finish.metrics) {
    Statement m = db_.prepare("INSERT OR REPLACE INTO metrics (run_id, metrics_json) VALUES (?1, ?2)");
    m.bind(1, run_id).bind(2, finish.metrics->dump()).run();
  }
  Statement s = db_.prepare(
      "UPDATE runs SET status = ?2, error = ?3, finished_at = ?4, sim_time = COALESCE(?5, sim_time), "
      "progress = CASE WHEN ?2 = 'completed' THEN 1.0 ELSE progress END WHERE id = ?1");
  s.bind(1, run_id)
      .bind(2, to_string(finish.status))
      .bind(3, finish.reason)
      .bind(4, clock_())
      .bind(5, finish.sim_time);
  s.run();
  tx.commit();
  return true;
}

DeleteResult RunRepository::delete_run(const std::string& run_id) {
  Transaction tx(db_);
  const auto state = run_state(db_, run_id);
  if (!state) return DeleteResult::not_found;
  if (!is_finished(state->status)) return DeleteResult::not_finished;
  Statement s = db_.prepare("DELETE FROM runs WHERE id = ?1");
  s.bind(1, run_id).run();
  tx.commit();
  return DeleteResult::deleted;
}

std::int64_t RunRepository::mark_unfinished_interrupted() {
  static const std::string sql =
      std::string(
          "UPDATE runs SET status = 'interrupted', finished_at = ?1, "
          "error = COALESCE(error, 'interrupted: the server stopped') WHERE status IN ") +
      kUnfinished;
  Transaction tx(db_);
  Statement s = db_.prepare(sql);
  s.bind(1, clock_()).run();
  const std::int64_t n = db_.changes();
  tx.commit();
  return n;
}

RetentionResult RunRepository::enforce_retention(const RetentionPolicy& policy) {
  RetentionResult result;
  {
    Transaction tx(db_);
    auto delete_oldest_finished = [&]() {
      std::string id;
      {
        Statement s = db_.prepare(kOldestFinished);
        if (!s.step()) return false;
        id = s.column_text(0);
      }
      Statement d = db_.prepare("DELETE FROM runs WHERE id = ?1");
      d.bind(1, id).run();
      result.deleted.push_back(std::move(id));
      return true;
    };
    if (policy.max_runs > 0)
      for (std::int64_t n = count_runs(); n > policy.max_runs && delete_oldest_finished(); --n) {
      }
    if (policy.max_bytes > 0)
      while (db_.used_bytes() > policy.max_bytes && delete_oldest_finished()) {
      }
    tx.commit();
  }
  if (!result.deleted.empty() && db_.in_autocommit()) db_.compact();
  result.used_bytes = db_.used_bytes();
  return result;
}

std::optional<RunRecord> RunRepository::get_run(const std::string& run_id) {
  Statement s = db_.prepare(kGetRun);
  s.bind(1, run_id);
  if (!s.step()) return std::nullopt;
  return read_run(s);
}

std::optional<RunStatus> RunRepository::get_status(const std::string& run_id) {
  const auto state = run_state(db_, run_id);
  if (!state) return std::nullopt;
  return state->status;
}

std::optional<std::pair<std::string, std::string>> RunRepository::get_owner(const std::string& run_id) {
  Statement s = db_.prepare("SELECT owner_id, owner_name FROM runs WHERE id = ?1");
  s.bind(1, run_id);
  if (!s.step()) return std::nullopt;
  return std::pair{s.column_text(0), s.column_text(1)};
}

ListPage RunRepository::list_runs(const ListQuery& query) {
  const int limit = std::clamp(query.limit, 1, 1000);
  const bool after = !query.cursor.empty();
  if (after && !is_valid_run_id(query.cursor))
    throw std::invalid_argument("list_runs: the cursor is not a run id");
  const char* sql = query.owner ? (query.status ? (after ? kIdsOwnerStatusAfter : kIdsOwnerStatus)
                                                : (after ? kIdsOwnerAfter : kIdsOwner))
                                : (query.status ? (after ? kIdsStatusAfter : kIdsStatus)
                                                : (after ? kIdsAllAfter : kIdsAll));
  ReadTransaction snapshot(db_);
  ListPage page;
  {
    Statement s = db_.prepare(sql);
    s.bind(1, limit + 1);
    if (after) s.bind(2, query.cursor);
    if (query.status) s.bind(3, to_string(*query.status));
    if (query.owner) s.bind(4, *query.owner);
    while (s.step()) {
      RunRecord r;
      r.id = s.column_text(0);
      r.status = status_of(s.column_text(1));
      page.runs.push_back(std::move(r));
    }
  }
  if (page.runs.size() > static_cast<std::size_t>(limit)) {
    page.runs.pop_back();
    page.next_cursor = page.runs.back().id;
  }
  std::vector<std::string> whole;  // the runs read whole, whose event counts are wanted
  for (RunRecord& r : page.runs) {
    if (query.id_only && query.id_only(r)) continue;
    Statement s = db_.prepare(kGetRun);
    s.bind(1, r.id);
    if (s.step()) r = read_run(s, query.with_config, query.raw_metrics);
    whole.push_back(r.id);
  }
  if (!whole.empty()) {
    auto counts = event_counts(whole);
    for (RunRecord& r : page.runs)
      if (auto it = counts.find(r.id); it != counts.end()) r.event_counts = std::move(it->second);
  }
  return page;
}

TelemetryChunk RunRepository::read_telemetry(const std::string& run_id, const TelemetryQuery& query) {
  ReadTransaction snapshot(db_);  // the pages below share it: one state of the run
  TelemetryPosition pos;
  TelemetryChunk out = read_telemetry_page(run_id, query, pos, std::numeric_limits<std::size_t>::max());
  const std::size_t n = out.n_rows();
  if (query.max_rows > 0 && n > query.max_rows) {
    const std::size_t k = (n + query.max_rows - 1) / query.max_rows;
    const auto cols = static_cast<std::size_t>(out.n_cols);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; i += k, ++kept)  // in place: row i moves to row kept <= i
      std::copy_n(out.data.begin() + static_cast<std::ptrdiff_t>(i * cols), cols,
                  out.data.begin() + static_cast<std::ptrdiff_t>(kept * cols));
    out.data.resize(kept * cols);
  }
  return out;
}

TelemetryChunk RunRepository::read_telemetry_page(const std::string& run_id, const TelemetryQuery& query,
                                                  TelemetryPosition& pos, std::size_t min_rows) {
  constexpr int kChunksPerQuery = 8;
  const std::size_t every = std::max<std::size_t>(query.every, 1);
  TelemetryChunk out;
  if (pos.done) return out;
  ReadTransaction snapshot(db_);
  const auto state = run_state(db_, run_id);
  if (!state) {
    pos.done = true;
    return out;
  }
  out.n_cols = static_cast<int>(state->n_columns);
  std::vector<double> rows;
  while (out.n_rows() < std::max<std::size_t>(min_rows, 1)) {
    Statement s = db_.prepare(
        "SELECT seq, n_cols, data FROM telemetry_chunks WHERE run_id = ?1 AND seq >= ?2 AND t_last >= ?3 "
        "AND t_first <= ?4 ORDER BY seq LIMIT ?5");
    s.bind(1, run_id)
        .bind(2, pos.next_seq)
        .bind(3, query.t_from)
        .bind(4, query.t_to)
        .bind(5, kChunksPerQuery);
    int read = 0;
    bool enough = false;
    while (!enough && s.step()) {
      ++read;
      pos.next_seq = s.column_int(0) + 1;
      const int n_cols = static_cast<int>(s.column_int(1));
      rows.clear();
      decode_doubles_into(s.column_blob(2), rows);
      if (n_cols <= 0 || rows.size() % static_cast<std::size_t>(n_cols) != 0)
        throw StoreError(-1, "corrupt telemetry chunk of run " + run_id);
      out.n_cols = n_cols;
      for (std::size_t i = 0; i < rows.size(); i += static_cast<std::size_t>(n_cols)) {
        const double t = rows[i];
        if (t < query.t_from || t > query.t_to) continue;
        if (pos.in_range++ % every != 0) continue;
        out.data.insert(out.data.end(), rows.begin() + static_cast<std::ptrdiff_t>(i),
                        rows.begin() + static_cast<std::ptrdiff_t>(i + static_cast<std::size_t>(n_cols)));
      }
      enough = out.n_rows() >= std::max<std::size_t>(min_rows, 1);
    }
    if (!enough && read < kChunksPerQuery) {
      pos.done = true;
      break;
    }
  }
  return out;
}

std::vector<EventRecord> RunRepository::events(const std::string& run_id) {
  Statement s = db_.prepare("SELECT t, kind, detail_json FROM events WHERE run_id = ?1 ORDER BY t, id");
  s.bind(1, run_id);
  std::vector<EventRecord> out;
  while (s.step())
    out.push_back({s.column_double(0), s.column_text(1), nlohmann::json::parse(s.column_text(2))});
  return out;
}

std::map<std::string, std::map<std::string, std::int64_t>> RunRepository::event_counts(
    const std::vector<std::string>& run_ids) {
  std::map<std::string, std::map<std::string, std::int64_t>> out;
  if (run_ids.empty()) return out;
  // The ids as one JSON array, so the statement's text stays constant (it is the cache key);
  // events_by_run finds each id's events.
  Statement s = db_.prepare(
      "SELECT run_id, kind, COUNT(*) FROM events WHERE run_id IN (SELECT value FROM json_each(?1)) "
      "GROUP BY run_id, kind");
  s.bind(1, nlohmann::json(run_ids).dump());
  while (s.step()) out[s.column_text(0)][s.column_text(1)] = s.column_int(2);
  return out;
}

std::map<RunStatus, std::int64_t> RunRepository::count_by_status() {
  std::map<RunStatus, std::int64_t> out;
  for (RunStatus st : kAllRunStatuses) out[st] = 0;
  Statement s = db_.prepare("SELECT status, COUNT(*) FROM runs GROUP BY status");
  while (s.step()) out[status_of(s.column_text(0))] = s.column_int(1);
  return out;
}

std::int64_t RunRepository::count_runs() {
  return db_.query_int("SELECT COUNT(*) FROM runs").value_or(0);
}

}  // namespace octosim::store
