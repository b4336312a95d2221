#pragma once
// What the sweep tests share: a small spec, its plan, and a sweep database flown from it.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "store/database.hpp"
#include "store/store_writer.hpp"
#include "sweep/sweep_merge.hpp"
#include "sweep/sweep_runner.hpp"

namespace octosim::sweep::testing {

using nlohmann::json;

/// 2 × 2 grid × 3 draws × 2 controllers = 24 flights of a 0.3 s hover.
inline json small_spec() {
  return json{{"base", {{"scenario", "hover"}, {"duration", 0.3}}},
              {"controllers", {"it2_adaptive", "pid"}},
              {"grid", {{"/plant/mass", {1.4, 1.8}}, {"/plant/Ix", {0.035, 0.05}}}},
              {"random",
               {{"n", 3},
                {"seed", 9},
                {"draws", {{"/plant/Iz", {{"dist", "uniform"}, {"min", 0.06}, {"max", 0.09}}}}}}},
              {"metrics", {"rmse/z", "max_abs_error/z", "effort", "settling_time/x"}}};
}

inline const MergeOptions kMerge{"test", "abc", true};

inline SweepPlan plan_of(const json& doc) {
  PlanResult r = load_sweep(doc);
  if (!r.ok()) throw std::runtime_error(r.errors.front().message());
  return std::move(*r.plan);
}

/// A sweep database file: the sweep of `plan` and `shard`, flown by run_sweep with `options`.
struct Flown {
  std::string sweep_id;
  RunSummary summary;
};
inline Flown fly(const std::filesystem::path& path, const SweepPlan& plan, RunnerOptions options = {}) {
  store::Database db = store::Database::open(path, store::source_migrations_dir());
  std::string id;
  {
    SweepRepository repo(db);
    id = open_sweep(repo, plan, options.shard, "test", "abc").id;
  }
  store::StoreWriter writer(std::move(db));
  Flown f{id, run_sweep(plan, id, writer, options)};
  writer.close();
  return f;
}

}  // namespace octosim::sweep::testing
