// GET /api/runs/{id}/internals?axis=x&t=12.3: one subsystem's insides at the control step
// nearest t (the contract of issue 14, engine/internals_json.hpp), by a re-flight of the run's
// stored config that the service checks against the stored telemetry.
#include <nlohmann/json.hpp>

#include "engine/internals.hpp"
#include "engine/internals_json.hpp"
#include "http/api.hpp"
#include "http/api_support.hpp"
#include "http/problem.hpp"
#include "http/text_util.hpp"
#include "store/run_id.hpp"

namespace octosim::http {

void add_internals_routes(Router& router, ApiContext& ctx) {
  router.add("GET", "/api/runs/{id}/internals", [&ctx](const Request& req, const RouteParams& p, Done done) {
    const std::string& id = p["id"];
    if (!store::is_valid_run_id(id)) return done(problem(404, "no run with this id", "run-not-found"));
    auto q = parse_query(req.query);
    if (!q) return done(query_escape_problem(req.query));
    const auto axis_text = query_value(*q, "axis");
    if (!axis_text) return done(query_problem("axis", "is required: one of x, y, z, phi, theta, psi"));
    const auto axis = engine::axis_from_name(*axis_text);
    if (!axis)
      return done(
          query_problem("axis", "must be one of x, y, z, phi, theta, psi, got " + quote_input(*axis_text)));
    const auto t_text = query_value(*q, "t");
    if (!t_text) return done(query_problem("t", "is required: the simulated time [s]"));
    const auto t = parse_double(*t_text);
    if (!t)
      return done(query_problem("t", "must be a number of simulated seconds, got " + quote_input(*t_text)));
    ctx.service.internals(id, *axis, *t, [done, id](service::Outcome<service::RunInternals> r) {
      if (!r.ok()) return done(problem_response(r.problem()));
      nlohmann::json body = engine::internals_to_json(r.value().snapshot);
      body["run"] = id;
      Response res = json_response(200, body);
      if (const auto& row_t = r.value().checked_row_t)  // shortest round-trip, as the body's numbers
        res.set_header("Octosim-Checked-Row-T", nlohmann::json(*row_t).dump());
      done(std::move(res));
    });
  });
}

}  // namespace octosim::http
