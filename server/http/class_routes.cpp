// The class: GET /api/class (every live run as a tile of the teacher's view) and POST
// /api/class/commands (one live command to every running run).
#include <cmath>
#include <nlohmann/json.hpp>

#include "config/run_config_json.hpp"
#include "http/access.hpp"
#include "http/api.hpp"
#include "http/api_support.hpp"
#include "http/problem.hpp"
#include "http/run_views.hpp"
#include "http/stream_json.hpp"
#include "http/text_util.hpp"
#include "service/class_view.hpp"

namespace octosim::http {

using nlohmann::json;

namespace {

constexpr std::int64_t kMaxPoints = 200, kDefaultPoints = 120;
constexpr double kMaxWindow = 600.0, kDefaultWindow = 30.0;

// A tile's trace is a drawing, a few pixels wide: millimetres and milliseconds are plenty, and
// keep a class of 100 in a body of a few hundred kB.
double milli(double v) {
  return std::round(v * 1000.0) / 1000.0;
}

json tile_json(const service::ClassTile& tile) {
  const store::RunRecord& r = tile.record;
  const engine::LiveTrack& k = tile.track;
  json j = {{"id", r.id},
            {"name", r.name},
            {"owner", owner_json(r.owner_id, r.owner_name)},
            {"scenario", r.scenario},
            {"controller", r.controller},
            {"status", to_string(k.status)},
            {"paused", k.paused},
            {"pace", k.pace},
            {"t", k.sim_time},
            {"progress", k.progress}};
  if (k.latest) {
    const double ex = k.latest->x - k.latest->x_d, ey = k.latest->y - k.latest->y_d, ez = k.z - k.z_d;
    j["tracking_error_m"] = std::sqrt(ex * ex + ey * ey + ez * ez);
    j["tracking_error_axes_m"] = {{"x", ex}, {"y", ey}, {"z", ez}};
    j["position_m"] = {{"x", k.latest->x}, {"y", k.latest->y}, {"z", k.z}};
  } else {
    j["tracking_error_m"] = nullptr;
    j["tracking_error_axes_m"] = nullptr;
    j["position_m"] = nullptr;
  }
  json t = json::array(), x = json::array(), y = json::array(), xd = json::array(), yd = json::array();
  for (const engine::TrackPoint& p : k.trace) {
    t.push_back(milli(p.t));
    x.push_back(milli(p.x));
    y.push_back(milli(p.y));
    xd.push_back(milli(p.x_d));
    yd.push_back(milli(p.y_d));
  }
  j["trace"] = {{"t", std::move(t)},
                {"x", std::move(x)},
                {"y", std::move(y)},
                {"x_ref", std::move(xd)},
                {"y_ref", std::move(yd)}};
  return j;
}

void get_class(ApiContext& ctx, const Request& req, Done done) {
  auto q = parse_query(req.query);
  if (!q) return done(query_escape_problem(req.query));
  std::int64_t points = kDefaultPoints;
  if (const auto text = query_value(*q, "points")) {
    const auto v = parse_int(*text);
    if (!v || *v < 2 || *v > kMaxPoints)
      return done(query_problem("points", "must be an integer in [2, " + std::to_string(kMaxPoints) +
                                              "], got " + quote_input(*text)));
    points = *v;
  }
  double window = kDefaultWindow;
  if (const auto text = query_value(*q, "window")) {
    const auto v = parse_double(*text);
    if (!v || !(*v > 0.0) || *v > kMaxWindow)
      return done(query_problem("window", "must be a number of simulated seconds in (0, " +
                                              config::shortest(kMaxWindow) + "] s, got " +
                                              quote_input(*text)));
    window = *v;
  }
  service::class_tiles(ctx.service, window, static_cast<std::size_t>(points),
                       [done](service::Outcome<std::vector<service::ClassTile>> tiles) {
                         if (!tiles.ok()) return done(problem_response(tiles.problem()));
                         json runs = json::array();
                         for (const service::ClassTile& tile : tiles.value()) runs.push_back(tile_json(tile));
                         const std::size_t n = runs.size();
                         done(json_response(200, {{"runs", std::move(runs)}, {"count", n}}));
                       });
}

void broadcast(ApiContext& ctx, const Request& req, Done done) {
  // The edge already refused a caller who may change nothing (401); a student may change their
  // own runs, but the whole class is the teacher's.
  if (ctx.access.mode() != AccessMode::open && !ctx.access.caller(req).teacher())
    return done(to_problem(
        Refused{403, "teacher-only",
                "only the teacher (Authorization: Bearer <token>) may send a command to every run"}));
  engine::Command command;
  if (auto err = parse_command_body(req, command)) return done(std::move(*err));
  service::broadcast_command(ctx.service, command, [done](std::vector<service::BroadcastAck> acks) {
    json list = json::array();
    std::size_t sent = 0;
    for (const service::BroadcastAck& a : acks) {
      json one = {{"run", a.run}, {"ok", a.reply.ok}, {"command", a.reply.command}};
      if (a.reply.ok) {
        one["t"] = a.reply.t;
        ++sent;
      } else {
        one["detail"] = a.reply.detail;
      }
      list.push_back(std::move(one));
    }
    done(json_response(200, {{"sent", sent}, {"acks", std::move(list)}}));
  });
}

}  // namespace

void add_class_routes(Router& router, ApiContext& ctx) {
  router.add("GET", "/api/class", [&ctx](const Request& req, const RouteParams&, Done done) {
    get_class(ctx, req, std::move(done));
  });
  router.add("POST", "/api/class/commands", [&ctx](const Request& req, const RouteParams&, Done done) {
    broadcast(ctx, req, std::move(done));
  });
}

}  // namespace octosim::http
