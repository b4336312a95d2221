// What a viewer of the controller internals costs (issue 14): taking one subsystem's snapshot
// from a flying Simulation, and writing it as the stream's JSON. A live run takes them at most
// 10 times a second of wall-clock time while a viewer asks, so the cost of watching is
// 10 × (take + JSON) per second; a run nobody watches does neither.
#include <benchmark/benchmark.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "config/run_config_json.hpp"
#include "engine/internals.hpp"
#include "engine/internals_json.hpp"

namespace octosim {
namespace {

std::unique_ptr<engine::Simulation> flying(const char* controller) {
  const config::ParseResult r = config::parse_run_config(
      nlohmann::json{{"scenario", "paper"}, {"controller", {{"type", controller}}}, {"record_every", 100}});
  auto sim = std::make_unique<engine::Simulation>(*r.config);
  sim->advance(5000, nullptr);
  return sim;
}

void BM_TakeInternals(benchmark::State& state) {
  const char* controller = state.range(0) ? "pid" : "it2_adaptive";
  const auto sim = flying(controller);
  const auto type =
      sim->has_estimates() ? control::ControllerType::it2_adaptive : control::ControllerType::pid;
  engine::InternalsSnapshot snap;
  for (auto _ : state) {
    benchmark::DoNotOptimize(take_internals(*sim, type, control::Axis::x, snap));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_TakeInternals)->Arg(0)->Arg(1)->ArgName("pid");

void BM_InternalsJson(benchmark::State& state) {
  const auto sim = flying("it2_adaptive");
  engine::InternalsSnapshot snap;
  take_internals(*sim, control::ControllerType::it2_adaptive, control::Axis::x, snap);
  std::size_t bytes = 0;
  for (auto _ : state) {
    nlohmann::json j = engine::internals_to_json(snap);
    j["type"] = "internals";
    const std::string text = j.dump();
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_InternalsJson);

}  // namespace
}  // namespace octosim
