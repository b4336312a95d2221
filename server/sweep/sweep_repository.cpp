#include "sweep/sweep_repository.hpp"

#include <algorithm>
#include <string>

#include "store/run_id.hpp"

namespace octosim::sweep {

using nlohmann::json;
using store::Statement;

namespace {

#define OCTOSIM_SWEEP_COLUMNS                                                                     \
  "s.id, s.name, s.spec_json, s.spec_hash, s.status, s.created_at, s.started_at, s.finished_at, " \
  "s.shard_index, s.shard_count, s.n_cases, s.n_flights, s.shard_flights, s.error, s.version, "   \
  "s.git_commit, (SELECT COUNT(*) FROM sweep_flights f WHERE f.sweep_id = s.id), s.owner_id, "    \
  "s.owner_name FROM sweeps s "

constexpr const char* kGetSweep = "SELECT " OCTOSIM_SWEEP_COLUMNS "WHERE s.id = ?1";
constexpr const char* kListSweeps = "SELECT " OCTOSIM_SWEEP_COLUMNS "ORDER BY s.id DESC";
constexpr const char* kFindSweep = "SELECT " OCTOSIM_SWEEP_COLUMNS
                                   "WHERE s.spec_hash = ?1 AND s.shard_index = ?2 AND s.shard_count = ?3 "
                                   "ORDER BY s.id DESC LIMIT 1";
#undef OCTOSIM_SWEEP_COLUMNS

// The flight columns read_flight() expects, then config_json when asked for.
#define OCTOSIM_FLIGHT_COLUMNS                                                                   \
  "f.case_index, f.controller_index, f.params_json, f.run_id, f.status, f.success, f.sim_time, " \
  "f.metrics_json, f.error"

RunStatus status_of(const std::string& s) {
  if (auto st = parse_run_status(s)) return *st;
  throw store::StoreError(-1, "unknown sweep status in database: " + s);
}

SweepRecord read_sweep(const Statement& s) {
  SweepRecord r;
  r.id = s.column_text(0);
  r.name = s.column_text(1);
  r.spec = json::parse(s.column_text(2));
  r.spec_hash = s.column_text(3);
  r.status = status_of(s.column_text(4));
  r.created_at = s.column_double(5);
  r.started_at = s.column_double_or_null(6);
  r.finished_at = s.column_double_or_null(7);
  r.shard_index = static_cast<int>(s.column_int(8));
  r.shard_count = static_cast<int>(s.column_int(9));
  r.n_cases = s.column_int(10);
  r.n_flights = s.column_int(11);
  r.shard_flights = s.column_int(12);
  r.error = s.column_text_or_null(13);
  r.version = s.column_text(14);
  r.git_commit = s.column_text(15);
  r.flights_recorded = s.column_int(16);
  r.owner_id = s.column_text(17);
  r.owner_name = s.column_text(18);
  return r;
}

void read_flight(const Statement& s, const std::vector<std::string>& metric_names, bool with_config,
                 FlightRecord& f) {
  f.case_index = s.column_int(0);
  f.controller_index = static_cast<int>(s.column_int(1));
  f.params = json::parse(s.column_text(2));
  f.run_id = s.column_text_or_null(3);
  const std::string status = s.column_text(4);
  f.status = parse_flight_status(status).value_or(FlightStatus::crashed);
  f.success = s.column_int(5) != 0;
  f.sim_time = s.column_double(6);
  const json metrics = json::parse(s.column_text(7));
  f.metrics.assign(metric_names.size(), std::nullopt);
  for (std::size_t i = 0; i < metric_names.size(); ++i)
    if (auto it = metrics.find(metric_names[i]); it != metrics.end() && it->is_number())
      f.metrics[i] = it->get<double>();
  f.error = s.column_text_or_null(8);
  if (with_config) f.config = json::parse(s.column_text(9));
}

}  // namespace

const char* to_string(FlightStatus s) {
  switch (s) {
    case FlightStatus::completed:
      return "completed";
    case FlightStatus::diverged:
      return "diverged";
    case FlightStatus::grounded:
      return "grounded";
    case FlightStatus::crashed:
      return "crashed";
  }
  return "crashed";
}

std::optional<FlightStatus> parse_flight_status(std::string_view name) {
  for (FlightStatus s :
       {FlightStatus::completed, FlightStatus::diverged, FlightStatus::grounded, FlightStatus::crashed})
    if (name == to_string(s)) return s;
  return std::nullopt;
}

std::string SweepRepository::create_sweep(SweepRecord s) {
  if (s.id.empty()) s.id = store::new_run_id();
  if (s.created_at <= 0.0) s.created_at = clock_();
  if (s.spec_hash.empty()) s.spec_hash = store::config_hash(s.spec);
  store::Transaction tx(db_);
  Statement st = db_.prepare(
      "INSERT INTO sweeps (id, name, spec_json, spec_hash, status, created_at, started_at, finished_at, "
      "shard_index, shard_count, n_cases, n_flights, shard_flights, error, version, git_commit, owner_id, "
      "owner_name) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18)");
  st.bind(1, s.id)
      .bind(2, s.name)
      .bind(3, s.spec.dump())
      .bind(4, s.spec_hash)
      .bind(5, octosim::to_string(s.status))
      .bind(6, s.created_at)
      .bind(7, s.started_at)
      .bind(8, s.finished_at)
      .bind(9, s.shard_index)
      .bind(10, s.shard_count)
      .bind(11, s.n_cases)
      .bind(12, s.n_flights)
      .bind(13, s.shard_flights)
      .bind(14, s.error)
      .bind(15, s.version)
      .bind(16, s.git_commit)
      .bind(17, s.owner_id)
      .bind(18, s.owner_name)
      .run();
  tx.commit();
  return s.id;
}

std::optional<SweepRecord> SweepRepository::get_sweep(const std::string& id) {
  Statement s = db_.prepare(kGetSweep);
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_sweep(s);
}

std::vector<SweepRecord> SweepRepository::list_sweeps() {
  std::vector<SweepRecord> out;
  Statement s = db_.prepare(kListSweeps);
  while (s.step()) out.push_back(read_sweep(s));
  return out;
}

std::optional<SweepRecord> SweepRepository::find_sweep(const std::string& spec_hash, int shard_index,
                                                       int shard_count) {
  Statement s = db_.prepare(kFindSweep);
  s.bind(1, spec_hash).bind(2, shard_index).bind(3, shard_count);
  if (!s.step()) return std::nullopt;
  return read_sweep(s);
}

bool SweepRepository::set_status(const std::string& id, RunStatus status, std::optional<std::string> error,
                                 Timing timing) {
  Statement s = db_.prepare(
      timing == Timing::now
          ? "UPDATE sweeps SET status = ?2, error = ?3, "
            "started_at = CASE WHEN ?2 = 'running' THEN COALESCE(started_at, ?4) ELSE started_at END, "
            "finished_at = CASE WHEN ?2 IN ('queued', 'running') THEN NULL ELSE ?4 END WHERE id = ?1"
          : "UPDATE sweeps SET status = ?2, error = ?3, "
            "finished_at = CASE WHEN ?2 IN ('queued', 'running') THEN finished_at ELSE COALESCE(finished_at, "
            "?4) "
            "END WHERE id = ?1");
  s.bind(1, id).bind(2, octosim::to_string(status)).bind(3, error).bind(4, clock_()).run();
  return db_.changes() == 1;
}

bool SweepRepository::set_times(const std::string& id, std::optional<double> started_at,
                                std::optional<double> finished_at) {
  Statement s = db_.prepare("UPDATE sweeps SET started_at = ?2, finished_at = ?3 WHERE id = ?1");
  s.bind(1, id).bind(2, started_at).bind(3, finished_at).run();
  return db_.changes() == 1;
}

bool SweepRepository::delete_sweep(const std::string& id) {
  store::Transaction tx(db_);
  {
    Statement runs = db_.prepare(
        "DELETE FROM runs WHERE id IN (SELECT run_id FROM sweep_flights WHERE sweep_id = ?1 AND run_id IS "
        "NOT NULL)");
    runs.bind(1, id).run();
  }
  {
    Statement values = db_.prepare("DELETE FROM sweep_metric_values WHERE sweep_id = ?1");
    values.bind(1, id).run();
  }
  Statement s = db_.prepare("DELETE FROM sweeps WHERE id = ?1");
  s.bind(1, id).run();
  const bool deleted = db_.changes() == 1;
  tx.commit();
  return deleted;
}

namespace {

/// Inserts one flight and its metric values; the caller holds a transaction.
bool insert_one(store::Database& db, const std::string& sweep_id, const FlightRecord& f,
                const std::vector<std::string>& metric_names) {
  json metrics = json::object();
  for (std::size_t i = 0; i < metric_names.size(); ++i)
    metrics[metric_names[i]] = i < f.metrics.size() && f.metrics[i] ? json(*f.metrics[i]) : json(nullptr);
  {
    Statement s = db.prepare(
        "INSERT OR IGNORE INTO sweep_flights (sweep_id, case_index, controller_index, params_json, "
        "config_json, "
        "run_id, status, success, sim_time, metrics_json, error) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)");
    s.bind(1, sweep_id)
        .bind(2, f.case_index)
        .bind(3, f.controller_index)
        .bind(4, f.params.dump())
        .bind(5, f.config.dump())
        .bind(6, f.run_id)
        .bind(7, to_string(f.status))
        .bind(8, f.success ? 1 : 0)
        .bind(9, f.sim_time)
        .bind(10, metrics.dump())
        .bind(11, f.error)
        .run();
  }
  if (db.changes() != 1) return false;  // already recorded
  for (std::size_t i = 0; i < metric_names.size(); ++i) {
    Statement v = db.prepare(
        "INSERT OR IGNORE INTO sweep_metric_values (sweep_id, metric, case_index, controller_index, value) "
        "VALUES (?1, ?2, ?3, ?4, ?5)");
    v.bind(1, sweep_id).bind(2, static_cast<int>(i)).bind(3, f.case_index).bind(4, f.controller_index);
    if (i < f.metrics.size() && f.metrics[i])
      v.bind(5, *f.metrics[i]);
    else
      v.bind_null(5);
    v.run();
  }
  return true;
}

}  // namespace

bool SweepRepository::insert_flight(const std::string& sweep_id, const FlightRecord& f,
                                    const std::vector<std::string>& metric_names) {
  return insert_flights(sweep_id, {&f}, metric_names) == 1;
}

std::size_t SweepRepository::insert_flights(const std::string& sweep_id,
                                            const std::vector<const FlightRecord*>& flights,
                                            const std::vector<std::string>& metric_names) {
  store::Transaction tx(db_);
  std::size_t added = 0;
  for (const FlightRecord* f : flights) added += insert_one(db_, sweep_id, *f, metric_names) ? 1 : 0;
  tx.commit();
  return added;
}

std::vector<std::int64_t> SweepRepository::recorded_flights(const std::string& sweep_id, int n_controllers) {
  std::vector<std::int64_t> out;
  Statement s = db_.prepare(
      "SELECT case_index, controller_index FROM sweep_flights WHERE sweep_id = ?1 "
      "ORDER BY case_index, controller_index");
  s.bind(1, sweep_id);
  while (s.step()) out.push_back(s.column_int(0) * n_controllers + s.column_int(1));
  std::sort(out.begin(), out.end());  // already, unless a controller index is out of range
  return out;
}

std::int64_t SweepRepository::count_flights(const std::string& sweep_id) {
  Statement s = db_.prepare("SELECT COUNT(*) FROM sweep_flights WHERE sweep_id = ?1");
  s.bind(1, sweep_id);
  return s.step() ? s.column_int(0) : 0;
}

std::map<FlightStatus, std::int64_t> SweepRepository::count_by_status(const std::string& sweep_id) {
  std::map<FlightStatus, std::int64_t> out = {{FlightStatus::completed, 0},
                                              {FlightStatus::diverged, 0},
                                              {FlightStatus::grounded, 0},
                                              {FlightStatus::crashed, 0}};
  Statement s = db_.prepare("SELECT status, COUNT(*) FROM sweep_flights WHERE sweep_id = ?1 GROUP BY status");
  s.bind(1, sweep_id);
  while (s.step())
    if (auto st = parse_flight_status(s.column_text(0))) out[*st] = s.column_int(1);
  return out;
}

FlightCounts SweepRepository::count_outcomes(const std::string& sweep_id) {
  FlightCounts out;
  Statement s = db_.prepare(
      "SELECT status, COUNT(*), SUM(success) FROM sweep_flights WHERE sweep_id = ?1 GROUP BY status");
  s.bind(1, sweep_id);
  while (s.step()) {
    const auto st = parse_flight_status(s.column_text(0));
    if (!st) continue;
    (*st == FlightStatus::completed  ? out.completed
     : *st == FlightStatus::diverged ? out.diverged
     : *st == FlightStatus::grounded ? out.grounded
                                     : out.crashed) += s.column_int(1);
    out.successes += s.column_int(2);
  }
  return out;
}

void SweepRepository::for_each_flight(const std::string& sweep_id,
                                      const std::vector<std::string>& metric_names,
                                      const std::function<void(const FlightRecord&)>& fn, bool with_config) {
  Statement s = db_.prepare(with_config ? "SELECT " OCTOSIM_FLIGHT_COLUMNS
                                          ", f.config_json FROM sweep_flights f WHERE f.sweep_id = ?1 "
                                          "ORDER BY f.case_index, f.controller_index"
                                        : "SELECT " OCTOSIM_FLIGHT_COLUMNS
                                          " FROM sweep_flights f WHERE f.sweep_id = ?1 "
                                          "ORDER BY f.case_index, f.controller_index");
  s.bind(1, sweep_id);
  FlightRecord f;
  while (s.step()) {
    read_flight(s, metric_names, with_config, f);
    fn(f);
  }
}

FlightPage SweepRepository::page_flights(const std::string& sweep_id,
                                         const std::vector<std::string>& metric_names, const FlightQuery& q) {
  // The SQL is assembled from constant fragments only; every value is bound.
  std::string where = " WHERE f.sweep_id = ?1";
  if (q.controller) where += " AND f.controller_index = ?2";
  if (q.status) where += " AND f.status = ?3";
  if (q.from_case) where += " AND f.case_index >= ?7";
  FlightPage page;
  {
    Statement c = db_.prepare("SELECT COUNT(*) FROM sweep_flights f" + where);
    c.bind(1, sweep_id);
    if (q.controller) c.bind(2, *q.controller);
    if (q.status) c.bind(3, to_string(*q.status));
    if (q.from_case) c.bind(7, *q.from_case);
    page.total = c.step() ? c.column_int(0) : 0;
  }
  std::string sql = std::string("SELECT ") + OCTOSIM_FLIGHT_COLUMNS +
                    (q.with_config ? ", f.config_json" : "") + " FROM sweep_flights f";
  const char* dir = q.descending ? " DESC" : " ASC";
  if (q.sort_metric) {
    sql +=
        " JOIN sweep_metric_values v ON v.sweep_id = f.sweep_id AND v.metric = ?4 AND v.case_index = "
        "f.case_index "
        "AND v.controller_index = f.controller_index" +
        where + " ORDER BY v.value IS NULL, v.value" + dir + ", f.case_index, f.controller_index";
  } else {
    sql += where + " ORDER BY f.case_index" + dir + ", f.controller_index" + dir;
  }
  sql += " LIMIT ?5 OFFSET ?6";
  Statement s = db_.prepare(sql);
  s.bind(1, sweep_id);
  if (q.controller) s.bind(2, *q.controller);
  if (q.status) s.bind(3, to_string(*q.status));
  if (q.sort_metric) s.bind(4, *q.sort_metric);
  s.bind(5, std::clamp(q.limit, 1, 1000)).bind(6, std::max<std::int64_t>(0, q.offset));
  if (q.from_case) s.bind(7, *q.from_case);
  while (s.step()) {
    FlightRecord f;
    read_flight(s, metric_names, q.with_config, f);
    page.flights.push_back(std::move(f));
  }
  return page;
}

std::optional<FlightRecord> SweepRepository::get_flight(const std::string& sweep_id, std::int64_t case_index,
                                                        int controller_index,
                                                        const std::vector<std::string>& metric_names) {
  Statement s =
      db_.prepare("SELECT " OCTOSIM_FLIGHT_COLUMNS
                  ", f.config_json FROM sweep_flights f WHERE f.sweep_id = ?1 AND f.case_index = ?2 "
                  "AND f.controller_index = ?3");
  s.bind(1, sweep_id).bind(2, case_index).bind(3, controller_index);
  if (!s.step()) return std::nullopt;
  FlightRecord f;
  read_flight(s, metric_names, true, f);
  return f;
}

std::vector<std::int64_t> SweepRepository::incomplete_cases(const std::string& sweep_id, std::int64_t n_cases,
                                                            int n_controllers) {
  std::vector<std::int64_t> out;
  Statement s = db_.prepare(
      "SELECT case_index, COUNT(*) FROM sweep_flights WHERE sweep_id = ?1 AND controller_index < ?2 "
      "GROUP BY case_index ORDER BY case_index");
  s.bind(1, sweep_id).bind(2, n_controllers);
  std::int64_t next = 0;
  while (s.step()) {
    const std::int64_t k = s.column_int(0);
    if (k >= n_cases) break;
    for (; next < k; ++next) out.push_back(next);
    if (s.column_int(1) < n_controllers) out.push_back(k);
    next = k + 1;
  }
  for (; next < n_cases; ++next) out.push_back(next);
  return out;
}

}  // namespace octosim::sweep
