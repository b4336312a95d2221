#include "app/sweep_commands.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "app/commands.hpp"
#include "config/run_config_json.hpp"
#include "store/database.hpp"
#include "store/store_writer.hpp"
#include "sweep/sweep_merge.hpp"
#include "sweep/sweep_report.hpp"
#include "sweep/sweep_runner.hpp"

namespace octosim::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// Bad spec or arguments: exit 2, each line on stderr.
struct BadInput {
  std::vector<std::string> lines;
};

/// `octosim sweep --help` shows its subcommands with their options (CLI11's "all" mode), so the
/// one page lists every flag.
class ExpandedFormatter : public CLI::Formatter {
 public:
  std::string make_help(const CLI::App* app, std::string name, CLI::AppFormatMode mode) const override {
    if (mode == CLI::AppFormatMode::Normal && !app->get_subcommands({}).empty())
      mode = CLI::AppFormatMode::All;
    return CLI::Formatter::make_help(app, std::move(name), mode);
  }
};

std::atomic<int> g_signal{0};
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}

/// SIGINT and SIGTERM set g_stop while alive; the previous handlers come back after.
class StopSignals {
 public:
  StopSignals() {
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

/// Why `path` cannot be read as a file or folder (the system's reason), empty when it can be.
std::string unreadable_reason(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec) return ec.message();
  if (!fs::exists(st)) return std::strerror(ENOENT);
  return "";
}

int bad_input(const BadInput& e) {
  for (const auto& l : e.lines) std::fprintf(stderr, "octosim: %s\n", l.c_str());
  return kExitBadConfig;
}

bool parse_count(const std::string& s, long long& out) {
  if (s.empty() || s.size() > 12) return false;
  for (char ch : s)
    if (ch < '0' || ch > '9') return false;
  out = std::stoll(s);
  return true;
}

/// "INDEX/COUNT": INDEX a number or "env" (JOB_COMPLETION_INDEX, else SLURM_ARRAY_TASK_ID).
sweep::Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos)
    throw BadInput{
        {"bad argument: --shard takes INDEX/COUNT (INDEX a number from 0 or \"env\"), got \"" + text + "\""}};
  std::string index = text.substr(0, slash);
  const std::string count = text.substr(slash + 1);
  long long n = 0, i = 0;
  if (!parse_count(count, n) || n < 1 || n > 1000000)
    throw BadInput{
        {"bad argument: --shard COUNT must be a whole number in [1, 1000000], got \"" + count + "\""}};
  std::string source = "--shard";
  if (index == "env") {
    const char* k8s = std::getenv("JOB_COMPLETION_INDEX");
    const char* slurm = std::getenv("SLURM_ARRAY_TASK_ID");
    if (k8s && *k8s) {
      index = k8s;
      source = "JOB_COMPLETION_INDEX";
    } else if (slurm && *slurm) {
      index = slurm;
      source = "SLURM_ARRAY_TASK_ID";
    } else {
      throw BadInput{
          {"bad argument: --shard env/" + count +
           ": neither JOB_COMPLETION_INDEX (Kubernetes Indexed Job) nor SLURM_ARRAY_TASK_ID (Slurm "
           "job array) is set"}};
    }
  }
  if (!parse_count(index, i))
    throw BadInput{{"bad argument: " + source + " must be a whole number from 0, got \"" + index + "\""}};
  if (i >= n)
    throw BadInput{{"bad argument: shard index " + index + " (" + source + ") is out of range for " + count +
                    " shards: it must be in [0, " + std::to_string(n - 1) + "]"}};
  return {static_cast<int>(i), static_cast<int>(n)};
}

std::string duration_text(double s) {
  if (!(s >= 0) || s > 1e7) return "--:--";
  const long long t = static_cast<long long>(s + 0.5);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lld:%02lld", t / 60, t % 60);
  return buf;
}

/// The progress bar: cases done / total, flights per second, time left. On a terminal only.
void draw_progress(const sweep::SweepProgress& p, int n_controllers) {
  constexpr int kWidth = 30;
  const double frac =
      p.flights_total > 0 ? static_cast<double>(p.flights_done) / static_cast<double>(p.flights_total) : 1.0;
  const int filled = static_cast<int>(frac * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar += std::string(static_cast<std::size_t>(kWidth - filled), '.');
  const double left = p.rate > 0 ? static_cast<double>(p.flights_total - p.flights_done) / p.rate : -1.0;
  std::fprintf(stderr, "\r[%s] %lld/%lld cases  %.1f cases/s  ETA %s ", bar.c_str(),
               static_cast<long long>(p.cases_done), static_cast<long long>(p.cases_total),
               p.rate / std::max(1, n_controllers), duration_text(left).c_str());
  std::fflush(stderr);
}

sweep::PlanResult load_spec(const SweepOptions& o) {
  sweep::SweepLimits limits;
  limits.hard_max_cases = o.case_cap;
  sweep::PlanResult r = sweep::load_sweep_text(read_text_file(o.spec_path), limits);
  if (!r.ok()) {
    BadInput bad;
    for (const auto& e : r.errors) bad.lines.push_back("bad sweep spec: " + o.spec_path + ": " + e.message());
    throw bad;
  }
  return r;
}

int cmd_sweep_run(const SweepOptions& o) {
  sweep::Shard shard;
  bool sharded = false;
  std::optional<sweep::SweepPlan> plan;
  try {
    if (!o.shard.empty()) {
      shard = parse_shard(o.shard);
      sharded = true;
    }
    plan = std::move(load_spec(o).plan);
  } catch (const BadInput& e) {
    return bad_input(e);
  }
  const fs::path dir = o.out.empty() ? fs::path(".") : fs::path(o.out);
  const fs::path path =
      dir / (sharded ? "shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".db"
                     : std::string("sweep.db"));
  std::error_code ec;
  fs::create_directories(dir, ec);
  store::Database db = store::Database::open(path, store::find_migrations_dir());
  sweep::SweepRecord record;
  {
    sweep::SweepRepository repo(db);
    for (const auto& s : repo.list_sweeps())
      if (s.spec_hash != plan->hash() || s.shard_index != shard.index || s.shard_count != shard.count) {
        std::fprintf(
            stderr,
            "octosim: bad argument: %s already holds sweep %s (spec %s, shard %d/%d), not this one (spec "
            "%s, shard %d/%d): choose another --out\n",
            path.c_str(), s.id.c_str(), s.spec_hash.c_str(), s.shard_index, s.shard_count,
            plan->hash().c_str(), shard.index, shard.count);
        return kExitBadConfig;
      }
    record = sweep::open_sweep(repo, *plan, shard, OCTOSIM_VERSION, OCTOSIM_GIT_COMMIT);
  }
  store::StoreWriter writer(std::move(db));

  sweep::RunnerOptions ro;
  ro.workers =
      o.workers > 0 ? o.workers : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ro.shard = shard;
  ro.version = OCTOSIM_VERSION;
  ro.git_commit = OCTOSIM_GIT_COMMIT;
  ro.cancel = &g_stop;
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  const int n_ctrl = plan->n_controllers();
  if (tty) ro.progress = [n_ctrl](const sweep::SweepProgress& p) { draw_progress(p, n_ctrl); };
  g_stop.store(false);
  g_signal.store(0);
  sweep::RunSummary summary;
  {
    StopSignals signals;
    summary = sweep::run_sweep(*plan, record.id, writer, ro);
  }
  // The summary's counts are the sweep's (this shard's): every flight recorded, whenever it was
  // flown; `this_invocation` is what this process flew.
  sweep::FlightCounts totals;
  try {
    totals = writer
                 .submit([&](store::RunRepository& r) {
                   return sweep::SweepRepository(r.database()).count_outcomes(record.id);
                 })
                 .get();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "octosim: %s: %s\n", path.c_str(), e.what());
    return kExitFailure;
  }
  writer.close();
  if (tty) std::fprintf(stderr, "\n");
  const sweep::SweepProgress& p = summary.progress;
  const std::int64_t flown = p.flights_done - p.flights_resumed;
  const double elapsed_ms = std::round(p.elapsed_s * 1000.0);  // to the millisecond: the last line's
  std::fprintf(
      stderr,
      "octosim: sweep %s%s: %lld of %lld cases, %lld of %lld flights recorded (%lld completed, %lld "
      "diverged, %lld grounded, %lld crashed; %lld successes); this invocation flew %lld in %s s, %lld were "
      "recorded already: %s (%s)\n",
      plan->hash().c_str(),
      sharded ? (", shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count)).c_str() : "",
      static_cast<long long>(p.cases_done), static_cast<long long>(p.cases_total),
      static_cast<long long>(totals.recorded()), static_cast<long long>(p.flights_total),
      static_cast<long long>(totals.completed), static_cast<long long>(totals.diverged),
      static_cast<long long>(totals.grounded), static_cast<long long>(totals.crashed),
      static_cast<long long>(totals.successes), static_cast<long long>(flown),
      config::shortest(elapsed_ms / 1000.0).c_str(), static_cast<long long>(p.flights_resumed), path.c_str(),
      to_string(summary.status));
  json out = {{"sweep", record.id},
              {"spec_hash", plan->hash()},
              {"db", path.string()},
              {"shard", {{"index", shard.index}, {"count", shard.count}}},
              {"status", to_string(summary.status)},
              {"cases", p.cases_total},
              {"flights", p.flights_total},
              {"cases_done", p.cases_done},
              {"flights_recorded", totals.recorded()},
              {"completed", totals.completed},
              {"diverged", totals.diverged},
              {"grounded", totals.grounded},
              {"crashed", totals.crashed},
              {"successes", totals.successes},
              {"this_invocation",
               {{"flights_already_recorded", p.flights_resumed},
                {"flights_flown", flown},
                {"completed", p.completed},
                {"diverged", p.diverged},
                {"grounded", p.grounded},
                {"crashed", p.crashed},
                {"successes", p.successes},
                {"elapsed_s", p.elapsed_s},
                {"rate_flights_per_s", p.rate}}}};
  std::cout << out.dump() << "\n";
  if (summary.status == RunStatus::cancelled) {
    const int sig = g_signal.load();
    std::fprintf(stderr, "octosim: stopped by signal %d; rerun the same command to resume\n", sig);
    return 128 + (sig > 0 ? sig : SIGINT);
  }
  if (summary.status != RunStatus::completed) {
    std::fprintf(stderr, "octosim: %s\n", summary.error.c_str());
    return kExitFailure;
  }
  if (totals.crashed > 0) {
    std::fprintf(stderr, "octosim: %lld flights could not be flown (status crashed; see report --csv)\n",
                 static_cast<long long>(totals.crashed));
    return kExitCrashed;
  }
  return kExitOk;
}

std::string case_list(const std::vector<std::int64_t>& cases, std::size_t max_shown) {
  std::string s;
  for (std::size_t i = 0; i < cases.size() && i < max_shown; ++i)
    s += (i ? ", " : "") + std::to_string(cases[i]);
  if (cases.size() > max_shown) s += ", ... (" + std::to_string(cases.size() - max_shown) + " more)";
  return s;
}

int cmd_sweep_merge(const SweepOptions& o) {
  // An input that is not there is an I/O failure (exit 1), as a file `run` cannot read is, and
  // so is finding nothing to merge: nothing is merged then.
  std::vector<fs::path> files;
  bool unreadable = false;
  for (const auto& in : o.inputs) {
    if (const std::string why = unreadable_reason(in); !why.empty()) {
      std::fprintf(stderr, "octosim: %s: cannot read: %s\n", in.c_str(), why.c_str());
      unreadable = true;
      continue;
    }
    auto found = sweep::sweep_files(in);
    if (found.empty())
      std::fprintf(stderr, "octosim: %s: no sweep databases (sweep.db, shard-*-of-*.db)\n", in.c_str());
    files.insert(files.end(), found.begin(), found.end());
  }
  if (unreadable) return kExitFailure;
  if (files.empty()) {
    std::fprintf(stderr, "octosim: nothing to merge: no sweep database in the folders or files given\n");
    return kExitFailure;
  }
  const fs::path path = fs::path(o.merge_out) / "sweep.db";
  sweep::MergeResult r;
  try {
    sweep::MergeOptions mo;
    mo.version = OCTOSIM_VERSION;
    mo.git_commit = OCTOSIM_GIT_COMMIT;
    r = sweep::merge_into_file(path, files, mo, store::find_migrations_dir());
  } catch (const sweep::SpecMismatch& e) {
    std::fprintf(stderr, "octosim: cannot merge: %s\n", e.what());
    return kExitBadConfig;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "octosim: cannot merge: %s\n", e.what());
    return kExitBadConfig;
  }
  std::fprintf(
      stderr,
      "octosim: merged %zu sweeps from %zu files into %s: %lld flights added, %lld of %lld recorded\n",
      r.sources.size(), files.size(), path.c_str(), static_cast<long long>(r.flights_added),
      static_cast<long long>(r.flights_recorded), static_cast<long long>(r.n_flights));
  json missing_shards = json::array();
  if (!r.missing_cases.empty()) {
    std::fprintf(stderr, "octosim: %zu of %lld cases missing: %s\n", r.missing_cases.size(),
                 static_cast<long long>(r.n_cases), case_list(r.missing_cases, 20).c_str());
    for (int n : r.shard_counts) {
      if (n <= 1) continue;
      std::map<int, std::int64_t> per_shard;
      for (std::int64_t k : r.missing_cases) ++per_shard[static_cast<int>(k % n)];
      std::string line;
      for (const auto& [i, count] : per_shard) {
        line += (line.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(n) + " (" +
                std::to_string(count) + " of " + std::to_string(sweep::shard_cases(r.n_cases, {i, n})) +
                " cases)";
        missing_shards.push_back({{"index", i}, {"count", n}, {"missing_cases", count}});
      }
      std::fprintf(stderr, "octosim: shards to rerun (octosim sweep run SPEC --shard INDEX/COUNT): %s\n",
                   line.c_str());
    }
  }
  json sources = json::array();
  for (const auto& s : r.sources)
    sources.push_back({{"path", s.path.string()},
                       {"sweep", s.sweep_id},
                       {"shard", {{"index", s.shard_index}, {"count", s.shard_count}}},
                       {"flights", s.flights}});
  json out = {{"sweep", r.sweep_id},
              {"spec_hash", r.spec_hash},
              {"db", path.string()},
              {"sources", sources},
              {"flights_added", r.flights_added},
              {"flights_recorded", r.flights_recorded},
              {"n_flights", r.n_flights},
              {"n_cases", r.n_cases},
              {"missing_cases", r.missing_cases.size()},
              {"missing_shards", missing_shards}};
  std::cout << out.dump() << "\n";
  return r.missing_cases.empty() ? kExitOk : kExitIncomplete;
}

int cmd_sweep_report(const SweepOptions& o) {
  fs::path path = o.report_dir;
  std::error_code ec;
  if (fs::is_directory(path, ec)) path /= "sweep.db";
  if (const std::string why = unreadable_reason(path); !why.empty()) {
    std::fprintf(
        stderr, "octosim: %s: cannot read: %s%s\n", path.c_str(), why.c_str(),
        fs::is_directory(o.report_dir, ec) ? " (merge shards first: octosim sweep merge DIR --out DIR)" : "");
    return kExitFailure;
  }
  store::Database db = store::Database::open_reader(path);
  sweep::SweepRepository repo(db);
  std::vector<sweep::SweepRecord> sweeps = repo.list_sweeps();
  if (sweeps.empty()) {
    std::fprintf(stderr, "octosim: bad argument: %s holds no sweep\n", path.c_str());
    return kExitBadConfig;
  }
  // The whole sweep (shard 0 of 1) if there is one, the newest first.
  const sweep::SweepRecord* chosen = &sweeps.front();
  for (const auto& s : sweeps)
    if (s.shard_count == 1) {
      chosen = &s;
      break;
    }
  const sweep::SweepPlan plan = sweep::stored_plan(*chosen);
  sweep::AggregateOptions ao;
  if (!o.worst.empty()) {
    const auto& m = plan.spec().metrics;
    auto it = std::find(m.begin(), m.end(), o.worst);
    if (it == m.end()) {
      std::string names;
      for (const auto& n : m) names += (names.empty() ? "" : ", ") + n;
      std::fprintf(stderr, "octosim: bad argument: --worst %s is not one of the sweep's metrics: %s\n",
                   o.worst.c_str(), names.c_str());
      return kExitBadConfig;
    }
    ao.worst_metric = static_cast<int>(it - m.begin());
  }
  std::ios::sync_with_stdio(false);
  if (o.csv) {
    sweep::write_csv(repo, *chosen, plan, std::cout);
    std::cout.flush();
    return kExitOk;
  }
  const sweep::SweepAggregates agg = sweep::aggregate_sweep(repo, *chosen, plan, ao);
  if (o.json)
    sweep::write_json(repo, *chosen, plan, agg, std::cout);
  else
    std::cout << sweep::format_report(*chosen, plan, agg);
  std::cout.flush();
  if (chosen->flights_recorded < chosen->n_flights)
    std::fprintf(stderr,
                 "octosim: %lld of %lld flights are recorded (a shard, or a merge with cases missing)\n",
                 static_cast<long long>(chosen->flights_recorded), static_cast<long long>(chosen->n_flights));
  return kExitOk;
}

}  // namespace

CLI::App* add_sweep_command(CLI::App& app, SweepOptions& o) {
  auto* s = app.add_subcommand("sweep", "many flights from one spec: run (sharded), merge, report");
  s->formatter(std::make_shared<ExpandedFormatter>());
  s->require_subcommand(1);

  o.run = s->add_subcommand("run",
                            "fly a sweep spec (or one shard of it) into DIR/sweep.db or DIR/shard-I-of-N.db");
  o.run->add_option("spec", o.spec_path, "sweep spec JSON file")->required();
  o.run->add_option("--workers", o.workers, "flights flown at once (0: one per core)")
      ->check(CLI::Range(0, 1024));
  o.run->add_option("--shard", o.shard,
                    "INDEX/COUNT: fly the cases k with k % COUNT == INDEX; INDEX may be env "
                    "(JOB_COMPLETION_INDEX, else SLURM_ARRAY_TASK_ID)");
  o.run->add_option("--out", o.out, "folder of the output database (created if missing)");
  o.run->add_option("--case-cap", o.case_cap, "hard cap on a spec's cases (its max_cases included)")
      ->check(CLI::Range(static_cast<std::int64_t>(1), static_cast<std::int64_t>(1) << 40));

  o.merge = s->add_subcommand("merge", "merge shard and sweep databases of one spec into DIR/sweep.db");
  o.merge->add_option("dirs", o.inputs, "folders (or files) holding sweep.db / shard-*-of-*.db")->required();
  o.merge->add_option("--out", o.merge_out, "folder of the merged sweep.db")->required();

  o.report =
      s->add_subcommand("report", "summarise a sweep: per controller, paired differences, worst cases");
  o.report->add_option("dir", o.report_dir, "folder holding sweep.db (or a sweep database file)")->required();
  auto* j = o.report->add_flag("--json", o.json, "the aggregates and every case as JSON");
  auto* c = o.report->add_flag("--csv", o.csv, "one row per case and controller: params, status, metrics");
  j->excludes(c);
  o.report->add_option("--worst", o.worst, "rank the worst cases by this metric (default: the spec's first)");
  return s;
}

int cmd_sweep(const SweepOptions& o) {
  try {
    if (o.run && *o.run) return cmd_sweep_run(o);
    if (o.merge && *o.merge) return cmd_sweep_merge(o);
    if (o.report && *o.report) return cmd_sweep_report(o);
  } catch (const BadInput& e) {
    return bad_input(e);
  }
  return kExitFailure;
}

}  // namespace octosim::app
