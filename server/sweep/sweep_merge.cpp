#include "sweep/sweep_merge.hpp"

#include <unistd.h>

#include <algorithm>
#include <set>

namespace octosim::sweep {

namespace fs = std::filesystem;
using store::Statement;

namespace {

bool is_sweep_file_name(const std::string& name) {
  if (name == "sweep.db") return true;
  if (!name.starts_with("shard-") || !name.ends_with(".db")) return false;
  return name.find("-of-") != std::string::npos;
}

fs::path canonical_or_absolute(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  return ec ? fs::absolute(p) : c;
}

/// ATTACHes a database for the lifetime of this object (outside any transaction).
class Attached {
 public:
  Attached(store::Database& db, const fs::path& path) : db_(db) {
    Statement s = db_.prepare("ATTACH DATABASE ?1 AS src");
    s.bind(1, path.string()).run();
  }
  ~Attached() {
    try {
      db_.exec("DETACH DATABASE src");
    } catch (...) {
    }
  }
  Attached(const Attached&) = delete;
  Attached& operator=(const Attached&) = delete;

 private:
  store::Database& db_;
};

bool has_sweeps(store::Database& db) {
  Statement s = db.prepare("SELECT 1 FROM src.sqlite_master WHERE type = 'table' AND name = 'sweep_flights'");
  return s.step();
}

}  // namespace

std::vector<fs::path> sweep_files(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (fs::is_regular_file(dir, ec)) return {dir};
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && is_sweep_file_name(e.path().filename().string())) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

MergeResult merge_sweeps(store::Database& out, const std::vector<fs::path>& inputs,
                         const MergeOptions& options) {
  MergeResult result;
  const fs::path out_path = canonical_or_absolute(out.path());
  std::string spec_json;
  std::string name;
  // First pass: what each input holds; every spec must be the same.
  for (const fs::path& in : inputs) {
    if (canonical_or_absolute(in) == out_path) continue;
    Attached src(out, in);
    if (!has_sweeps(out)) continue;
    Statement s = out.prepare(
        "SELECT s.id, s.spec_hash, s.shard_index, s.shard_count, s.spec_json, s.name, "
        "(SELECT COUNT(*) FROM src.sweep_flights f WHERE f.sweep_id = s.id), s.started_at, s.finished_at "
        "FROM src.sweeps s ORDER BY s.id");
    while (s.step()) {
      MergeSource m{in,
                    s.column_text(0),
                    s.column_text(1),
                    static_cast<int>(s.column_int(2)),
                    static_cast<int>(s.column_int(3)),
                    s.column_int(6),
                    s.column_double_or_null(7),
                    s.column_double_or_null(8)};
      if (!result.sources.empty() && m.spec_hash != result.sources.front().spec_hash)
        throw SpecMismatch("different specs: " + result.sources.front().path.string() + " holds spec " +
                           result.sources.front().spec_hash + ", " + in.string() + " holds spec " +
                           m.spec_hash);
      if (result.sources.empty()) {
        spec_json = s.column_text(4);
        name = s.column_text(5);
      }
      result.sources.push_back(std::move(m));
    }
  }
  if (result.sources.empty()) throw std::invalid_argument("no sweep found in the inputs");
  result.spec_hash = result.sources.front().spec_hash;
  std::set<int> counts;
  for (const auto& s : result.sources) counts.insert(s.shard_count);
  result.shard_counts.assign(counts.begin(), counts.end());

  SweepRepository repo(out);
  for (const SweepRecord& s : repo.list_sweeps())
    if (options.single_spec_output && s.spec_hash != result.spec_hash)
      throw SpecMismatch("different specs: the output " + out.path().string() + " holds spec " + s.spec_hash +
                         ", " + result.sources.front().path.string() + " holds spec " + result.spec_hash);

  // The output's sweep: the whole of it, shard 0 of 1.
  std::optional<SweepRecord> target = repo.find_sweep(result.spec_hash, 0, 1);
  const bool created = !target;
  {
    Attached src(out, result.sources.front().path);
    Statement s = out.prepare("SELECT n_cases, n_flights FROM src.sweeps WHERE id = ?1");
    s.bind(1, result.sources.front().sweep_id);
    if (s.step()) {
      result.n_cases = s.column_int(0);
      result.n_flights = s.column_int(1);
    }
  }
  if (!target) {
    SweepRecord r;
    r.name = name;
    r.spec = nlohmann::json::parse(spec_json);
    r.spec_hash = result.spec_hash;
    r.status = RunStatus::running;
    r.n_cases = result.n_cases;
    r.n_flights = result.n_flights;
    r.shard_flights = result.n_flights;
    r.version = options.version;
    r.git_commit = options.git_commit;
    r.id = repo.create_sweep(r);
    target = repo.get_sweep(r.id);
  }
  result.sweep_id = target->id;
  const std::int64_t before = repo.count_flights(result.sweep_id);

  // Second pass: each input's flights not yet in the output, with the runs they keep.
  for (MergeSource& m : result.sources) {
    if (m.sweep_id == result.sweep_id && canonical_or_absolute(m.path) == out_path) continue;
    Attached src(out, m.path);
    store::Transaction tx(out);
    out.exec("CREATE TEMP TABLE IF NOT EXISTS merge_new_runs (id TEXT PRIMARY KEY NOT NULL)");
    out.exec("DELETE FROM temp.merge_new_runs");
    {
      Statement s = out.prepare(
          "INSERT OR IGNORE INTO temp.merge_new_runs SELECT f.run_id FROM src.sweep_flights f "
          "WHERE f.sweep_id = ?1 AND f.run_id IS NOT NULL AND f.run_id NOT IN (SELECT id FROM main.runs) "
          "AND f.run_id IN (SELECT id FROM src.runs) AND NOT EXISTS (SELECT 1 FROM main.sweep_flights g "
          "WHERE g.sweep_id = ?2 AND g.case_index = f.case_index AND g.controller_index = "
          "f.controller_index)");
      s.bind(1, m.sweep_id).bind(2, result.sweep_id).run();
    }
    out.exec(
        "INSERT INTO main.runs (id, name, scenario, controller, status, config_json, created_at, started_at, "
        "finished_at, progress, sim_time, error, version, git_commit, config_hash, columns_json, "
        "telemetry_rows, "
        "telemetry_bytes) SELECT id, name, scenario, controller, status, config_json, created_at, "
        "started_at, "
        "finished_at, progress, sim_time, error, version, git_commit, config_hash, columns_json, "
        "telemetry_rows, "
        "telemetry_bytes FROM src.runs WHERE id IN (SELECT id FROM temp.merge_new_runs)");
    out.exec(
        "INSERT INTO main.metrics (run_id, metrics_json) SELECT run_id, metrics_json FROM src.metrics "
        "WHERE run_id IN (SELECT id FROM temp.merge_new_runs)");
    out.exec(
        "INSERT INTO main.telemetry_chunks (run_id, seq, t_first, t_last, n_rows, n_cols, data) "
        "SELECT run_id, seq, t_first, t_last, n_rows, n_cols, data FROM src.telemetry_chunks "
        "WHERE run_id IN (SELECT id FROM temp.merge_new_runs) ORDER BY run_id, seq");
    out.exec(
        "INSERT INTO main.events (run_id, t, kind, detail_json) SELECT run_id, t, kind, detail_json "
        "FROM src.events WHERE run_id IN (SELECT id FROM temp.merge_new_runs) ORDER BY id");
    {
      Statement s = out.prepare(
          "INSERT OR IGNORE INTO main.sweep_flights (sweep_id, case_index, controller_index, params_json, "
          "config_json, run_id, status, success, sim_time, metrics_json, error) "
          "SELECT ?2, f.case_index, f.controller_index, f.params_json, f.config_json, "
          "CASE WHEN f.run_id IN (SELECT id FROM main.runs) THEN f.run_id END, f.status, f.success, "
          "f.sim_time, "
          "f.metrics_json, f.error FROM src.sweep_flights f WHERE f.sweep_id = ?1 "
          "ORDER BY f.case_index, f.controller_index");
      s.bind(1, m.sweep_id).bind(2, result.sweep_id).run();
      m.flights_added = out.changes();
    }
    {
      Statement s = out.prepare(
          "INSERT OR IGNORE INTO main.sweep_metric_values (sweep_id, metric, case_index, controller_index, "
          "value) "
          "SELECT ?2, metric, case_index, controller_index, value FROM src.sweep_metric_values "
          "WHERE sweep_id = ?1");
      s.bind(1, m.sweep_id).bind(2, result.sweep_id).run();
    }
    tx.commit();
  }

  result.flights_recorded = repo.count_flights(result.sweep_id);
  result.flights_added = result.flights_recorded - before;
  const int n_ctrl = result.n_cases > 0 ? static_cast<int>(result.n_flights / result.n_cases) : 1;
  result.missing_cases = repo.incomplete_cases(result.sweep_id, result.n_cases, n_ctrl);
  if (!created && result.flights_added == 0) return result;  // nothing new: not its status, not its times

  std::optional<double> started = target->started_at, finished = target->finished_at;
  bool brought_finish = false;
  for (const MergeSource& m : result.sources) {
    if (m.flights_added == 0) continue;
    if (m.started_at && (!started || *m.started_at < *started)) started = m.started_at;
    if (m.finished_at && (!finished || *m.finished_at > *finished)) finished = m.finished_at;
    brought_finish = brought_finish || m.finished_at.has_value();
  }
  repo.set_status(result.sweep_id,
                  result.missing_cases.empty() ? RunStatus::completed : RunStatus::interrupted,
                  result.missing_cases.empty()
                      ? std::nullopt
                      : std::optional<std::string>(std::to_string(result.missing_cases.size()) + " of " +
                                                   std::to_string(result.n_cases) + " cases missing"),
                  Timing::keep);
  // Without a finish among the flights brought, set_status's (the merge's time) stands.
  if (!brought_finish) finished = repo.get_sweep(result.sweep_id)->finished_at;
  repo.set_times(result.sweep_id, started, finished);
  return result;
}

MergeResult merge_into_file(const fs::path& out_path, const std::vector<fs::path>& inputs,
                            const MergeOptions& options, const fs::path& migrations_dir) {
  std::error_code ec;
  if (fs::exists(out_path, ec)) {
    store::Database db = store::Database::open(out_path, migrations_dir);
    return merge_sweeps(db, inputs, options);
  }
  const fs::path dir = out_path.has_parent_path() ? out_path.parent_path() : fs::path(".");
  fs::path made;  // the outermost folder that Database::open will create
  for (fs::path p = dir; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    made = p;
    if (p == p.parent_path()) break;
  }
  // Not a name sweep_files() picks up, so a merge of the same folder does not read it.
  const fs::path temp = dir / ("." + out_path.filename().string() + ".merging-" + std::to_string(::getpid()));
  try {
    MergeResult r;
    {
      store::Database db = store::Database::open(temp, migrations_dir);
      r = merge_sweeps(db, inputs, options);
    }  // closed: its write-ahead log is in the file now
    fs::rename(temp, out_path);
    return r;
  } catch (...) {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(temp.string() + suffix, ec);
    if (!made.empty())
      for (fs::path p = dir;; p = p.parent_path()) {
        fs::remove(p, ec);  // only if empty: it holds nothing but what this call made
        if (p == made || p == p.parent_path()) break;
      }
    throw;
  }
}

}  // namespace octosim::sweep
