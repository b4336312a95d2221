#include "engine/cost_model.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "config/run_config_json.hpp"

namespace octosim::engine {

namespace {
constexpr double kPriorDtControl = 0.001;  // [s] the prior's dt_control
bool positive(double x) {
  return std::isfinite(x) && x > 0.0;
}
}  // namespace

std::string cost_kind(const config::RunConfig& config) {
  const nlohmann::json j = config::to_json(config);
  auto name = [&](const char* block, const char* field) {
    const auto b = j.find(block);
    if (b == j.end() || !b->is_object()) return std::string("?");
    const auto f = b->find(field);
    return f != b->end() && f->is_string() ? f->get<std::string>() : std::string("?");
  };
  std::string kind =
      name("controller", "type") + "/" + name("estimator", "type") + "/" + name("sensors", "model");
  if (config.fdi.enabled) kind += "/fdi";
  return kind + " @ " + config::shortest(config.dt_control) + " s";
}

CostModel::CostModel(double prior) : prior_(prior) {
  if (!positive(prior)) throw std::invalid_argument("CostModel: the prior must be a positive number");
}

double CostModel::cost(const std::string& kind, double dt_control) const {
  if (const auto it = learned_.find(kind); it != learned_.end()) return it->second.cost;
  return positive(dt_control) ? prior_ * kPriorDtControl / dt_control : prior_;
}

void CostModel::observe(const std::string& kind, double cpu_s, double sim_s) {
  if (!positive(cpu_s) || !positive(sim_s) || sim_s < kMinSimSeconds) return;
  const double x = cpu_s / sim_s;
  auto [it, fresh] = learned_.try_emplace(kind, Learned{x, 0});
  Learned& l = it->second;
  if (!fresh) l.cost += kAlpha * (x - l.cost);
  ++l.samples;
}

double paced_cost(double pace, double cost_per_sim_second) {
  if (!(pace > 0.0)) return 1.0;  // as fast as it can: one whole worker
  return std::min(1.0, pace * cost_per_sim_second);
}

}  // namespace octosim::engine
