#include "http/api.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "config/presets.hpp"
#include "config/run_config_json.hpp"
#include "engine/command_json.hpp"
#include "engine/telemetry.hpp"
#include "http/openapi.hpp"
#include "http/problem.hpp"
#include "http/run_recorder.hpp"
#include "http/text_util.hpp"
#include "store/run_id.hpp"

namespace octosim::http {

using nlohmann::json;

namespace {

constexpr int kMaxJsonDepth = 32;
constexpr std::size_t kMaxCompareIds = 20;

std::string dump(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

Response json_response(int status, const json& body) {
  Response r;
  r.status = status;
  r.body = dump(body);
  return r;
}

Response bad_param(const std::string& name, const std::string& why) {
  Response r = problem(400, "query parameter " + name + ": " + why, "bad-parameter",
                       {config::FieldError{"", name + ": " + why}});
  return r;
}

json optional_json(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}
json optional_json(const std::optional<std::string>& v) {
  return v ? json(*v) : json(nullptr);
}

json event_json(const store::EventRecord& e) {
  json out = {{"t", e.t}, {"kind", e.kind}};
  if (e.detail.is_object())
    for (auto it = e.detail.begin(); it != e.detail.end(); ++it)
      if (it.key() != "t" && it.key() != "kind") out[it.key()] = it.value();
  return out;
}

json event_json(const engine::FlightEvent& e) {
  return {{"t", e.t}, {"kind", e.kind}, {"detail", e.detail}};
}

json links(const std::string& id) {
  const std::string base = "/api/runs/" + id;
  return {{"self", base},
          {"telemetry", base + "/telemetry"},
          {"stream", base + "/stream"},
          {"commands", base + "/commands"},
          {"cancel", base + "/cancel"}};
}

/// The headline metrics shown in lists.
json summary_metrics(const std::optional<json>& m) {
  if (!m || !m->is_object()) return nullptr;
  json s = json::object();
  for (const char* k : {"rmse", "max_abs_error", "max_tilt", "saturation_fraction", "effort", "energy",
                        "steps", "wall_time_s", "realtime_factor"})
    if (auto it = m->find(k); it != m->end()) s[k] = *it;
  return s;
}

bool is_live_status(engine::LiveStatus s) {
  return s == engine::LiveStatus::queued || s == engine::LiveStatus::running ||
         s == engine::LiveStatus::paused;
}

/// The status to show: the engine's while it is live, else the store's.
void overlay_live(json& out, const store::RunRecord& rec, const std::optional<engine::RunSnapshot>& snap) {
  out["status"] = store::to_string(rec.status);
  out["progress"] = rec.progress;
  out["sim_time"] = rec.sim_time;
  out["paused"] = false;
  if (snap && !store::is_finished(rec.status) && is_live_status(snap->status)) {
    out["status"] = store::to_string(to_store_status(snap->status));
    out["paused"] = snap->status == engine::LiveStatus::paused;
    out["progress"] = snap->progress;
    out["sim_time"] = snap->sim_time;
    out["pace"] = snap->pace;
  }
}

json run_summary(const store::RunRecord& r, const std::optional<engine::RunSnapshot>& snap) {
  json out = {{"id", r.id},
              {"name", r.name},
              {"scenario", r.scenario},
              {"controller", r.controller},
              {"created_at", r.created_at},
              {"started_at", optional_json(r.started_at)},
              {"finished_at", optional_json(r.finished_at)},
              {"error", optional_json(r.error)},
              {"metrics", summary_metrics(r.metrics)}};
  overlay_live(out, r, snap);
  return out;
}

bool media_is_json(std::string_view ct) {
  const auto semi = ct.find(';');
  std::string base(ct.substr(0, semi));
  while (!base.empty() && base.back() == ' ') base.pop_back();
  std::transform(base.begin(), base.end(), base.begin(),
                 [](unsigned char c) { return static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c); });
  return base == "application/json" || (base.size() > 5 && base.ends_with("+json"));
}

/// Parses a request body as a JSON document with the edge's limits; an error response otherwise.
std::optional<Response> parse_body(const Request& req, json& doc) {
  std::string_view body = req.body;
  if (body.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    if (req.has_header("content-type") && !media_is_json(req.header("content-type")))
      return problem(415, "send the body as Content-Type: application/json", "unsupported-media-type");
    doc = json::object();
    return std::nullopt;
  }
  if (!media_is_json(req.header("content-type")))
    return problem(415, "send the body as Content-Type: application/json", "unsupported-media-type");
  if (json_nesting_depth(body, kMaxJsonDepth) > kMaxJsonDepth)
    return problem(400, "JSON nesting deeper than " + std::to_string(kMaxJsonDepth), "invalid-json",
                   {config::FieldError{"", "JSON nesting deeper than " + std::to_string(kMaxJsonDepth)}});
  try {
    doc = json::parse(body.begin(), body.end());
  } catch (const json::parse_error& e) {
    const std::string d = "invalid JSON at byte " + std::to_string(e.byte);
    return problem(400, d, "invalid-json", {config::FieldError{"", d}});
  } catch (const json::exception&) {
    const std::string d = "invalid JSON: a number is out of range";
    return problem(400, d, "invalid-json", {config::FieldError{"", d}});
  }
  return std::nullopt;
}

std::vector<std::string> split_path(std::string_view path) {
  std::vector<std::string> out;
  std::size_t start = 1;
  while (start <= path.size()) {
    std::size_t slash = path.find('/', start);
    if (slash == std::string_view::npos) slash = path.size();
    out.emplace_back(path.substr(start, slash - start));
    start = slash + 1;
  }
  return out;
}

Response method_not_allowed(const char* allow) {
  Response r = problem(405, std::string("allowed: ") + allow, "method-not-allowed");
  r.set_header("Allow", allow);
  return r;
}

std::optional<std::string> query_value(const std::vector<std::pair<std::string, std::string>>& q,
                                       std::string_view key) {
  for (const auto& [k, v] : q)
    if (k == key) return v;
  return std::nullopt;
}

bool constant_time_equal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

Api::Api(ServiceOptions options, engine::RunManager& runs, store::Store& store, ServerMetrics& metrics)
    : options_(std::move(options)),
      runs_(runs),
      store_(store),
      metrics_(metrics),
      limiter_(options_.run_rate, options_.run_burst),
      files_(options_.web_root),
      openapi_text_(dump(openapi_document(options_.version))) {}

Api::~Api() = default;

bool Api::authorized(const Request& req) const {
  if (options_.token.empty()) return true;
  const std::string_view auth = req.header("authorization");
  constexpr std::string_view kBearer = "Bearer ";
  if (auth.size() > kBearer.size() && auth.substr(0, kBearer.size()) == kBearer)
    return constant_time_equal(auth.substr(kBearer.size()), options_.token);
  return false;
}

bool Api::origin_allowed(const Request& req) const {
  if (!req.has_header("origin")) return true;
  const std::string_view origin = req.header("origin");
  const std::string_view host = req.header("host");
  if (!host.empty() && (origin == "http://" + std::string(host) || origin == "https://" + std::string(host)))
    return true;
  return cors_origin(req).has_value();
}

std::optional<std::string> Api::cors_origin(const Request& req) const {
  if (!req.has_header("origin")) return std::nullopt;
  const std::string_view origin = req.header("origin");
  for (const auto& o : options_.allow_origins)
    if (o == origin || o == "*") return std::string(origin);
  return std::nullopt;
}

void Api::handle(const Request& req, Done done) {
  bool deferred = false;
  Response r;
  try {
    r = route(req, done, deferred);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "octosim serve: %s %s: %s\n", req.method.c_str(), req.path.c_str(), e.what());
    r = problem(500, "internal error", "internal");
    deferred = false;
  }
  if (deferred) return;
  if (auto origin = cors_origin(req)) {
    r.set_header("Access-Control-Allow-Origin", *origin);
    r.set_header("Vary", "Origin");
  }
  done(std::move(r));
}

Response Api::route(const Request& req, Done& done, bool& deferred) {
  const std::string& m = req.method;
  const bool api = req.path == "/api" || req.path.starts_with("/api/");
  if (m == "OPTIONS") {
    if (auto origin = cors_origin(req)) {
      Response r;
      r.status = 204;
      r.content_type.clear();
      r.set_header("Access-Control-Allow-Methods", "GET, HEAD, POST, DELETE, OPTIONS");
      r.set_header("Access-Control-Allow-Headers", "Content-Type, Authorization");
      r.set_header("Access-Control-Max-Age", "600");
      return r;
    }
    Response r;
    r.status = 204;
    r.content_type.clear();
    r.set_header("Allow", "GET, HEAD, POST, DELETE, OPTIONS");
    return r;
  }
  if (req.path == "/metrics") {
    if (m != "GET" && m != "HEAD") return method_not_allowed("GET, HEAD");
    return prometheus();
  }
  if (!api) {
    if (m != "GET" && m != "HEAD") return method_not_allowed("GET, HEAD");
    return files_.serve(req);
  }
  const std::vector<std::string> seg = split_path(req.path);  // seg[0] == "api"
  const bool get = m == "GET" || m == "HEAD";
  const bool writes = m == "POST" || m == "DELETE" || m == "PUT" || m == "PATCH";
  if (writes && !authorized(req)) {
    Response r = problem(401, "this server needs Authorization: Bearer <token> to create, change or delete",
                         "unauthorized");
    r.set_header("WWW-Authenticate", "Bearer");
    return r;
  }
  if (seg.size() == 2) {
    const std::string& s = seg[1];
    if (s == "health") return get ? health() : method_not_allowed("GET, HEAD");
    if (s == "scenarios") return get ? scenarios() : method_not_allowed("GET, HEAD");
    if (s == "controllers") return get ? controllers() : method_not_allowed("GET, HEAD");
    if (s == "openapi.json") return get ? openapi() : method_not_allowed("GET, HEAD");
    if (s == "compare") return get ? compare(req) : method_not_allowed("GET, HEAD");
    if (s == "runs") {
      if (get) return list_runs(req);
      if (m == "POST") return create_run(req);
      return method_not_allowed("GET, HEAD, POST");
    }
  }
  if (seg.size() >= 3 && seg[1] == "runs") {
    const std::string& id = seg[2];
    if (!store::is_valid_run_id(id)) return problem(404, "no run with this id", "run-not-found");
    if (seg.size() == 3) {
      if (get) return get_run(id);
      if (m == "DELETE") return delete_run(id);
      return method_not_allowed("GET, HEAD, DELETE");
    }
    if (seg.size() == 4) {
      const std::string& s = seg[3];
      if (s == "telemetry") return get ? telemetry(id, req) : method_not_allowed("GET, HEAD");
      if (s == "commands") return m == "POST" ? command(id, req, done, deferred) : method_not_allowed("POST");
      if (s == "cancel") return m == "POST" ? cancel(id) : method_not_allowed("POST");
      if (s == "stream")
        return problem(426, "this is a WebSocket endpoint: send an Upgrade request", "upgrade-required");
    }
  }
  return problem(404, "no such API endpoint", "not-found");
}

Response Api::health() {
  const engine::EngineStats s = runs_.stats();
  return json_response(200, {{"status", "ok"},
                             {"version", options_.version},
                             {"git_commit", options_.git_commit},
                             {"workers", s.workers},
                             {"busy_workers", s.busy_workers},
                             {"queue_depth", s.queued},
                             {"active_runs", s.active},
                             {"accepting", runs_.can_accept()}});
}

Response Api::scenarios() {
  json list = json::array();
  for (const auto& p : config::preset_list())
    list.push_back({{"name", p.name},
                    {"description", p.description},
                    {"config", config::to_json(*config::preset(p.name))}});
  return json_response(200, {{"scenarios", list}});
}

Response Api::controllers() {
  json list = json::array();
  for (const char* type : {"it2_adaptive", "t1_adaptive", "smc", "pid"}) {
    const auto r = config::parse_run_config(json{{"controller", {{"type", type}}}});
    if (!r.ok()) continue;
    list.push_back({{"type", type}, {"config", config::to_json(*r.config)["controller"]}});
  }
  return json_response(200, {{"controllers", list}});
}

Response Api::create_run(const Request& req) {
  if (limiter_.enabled()) {
    const auto d = limiter_.take(req.client);
    if (!d.allowed) {
      Response r = problem(429, "too many runs created from this address; retry later", "rate-limited");
      r.set_header("Retry-After", std::to_string(d.retry_after_s));
      return r;
    }
  }
  json doc;
  if (auto err = parse_body(req, doc)) return *err;
  const config::ParseResult parsed = config::parse_run_config(doc);
  if (!parsed.ok()) {
    std::string detail;
    for (const auto& e : parsed.errors) detail += (detail.empty() ? "" : "; ") + e.message();
    return problem(400, detail, "invalid-config", parsed.errors);
  }
  if (!runs_.can_accept()) {
    Response r = problem(503, "the run queue is full; retry later", "queue-full");
    r.set_header("Retry-After", std::to_string(options_.retry_after_s));
    return r;
  }
  const config::RunConfig& cfg = *parsed.config;
  const json normalised = config::to_json(cfg);
  store::RunRecord rec;
  rec.id = store::new_run_id();
  rec.name = cfg.name;
  rec.scenario = cfg.scenario;
  rec.controller = normalised["controller"]["type"].get<std::string>();
  rec.config = normalised;
  rec.version = options_.version;
  rec.git_commit = options_.git_commit;
  const bool estimates = cfg.controller.type == control::ControllerType::it2_adaptive ||
                         cfg.controller.type == control::ControllerType::t1_adaptive;
  rec.columns = engine::telemetry_columns(estimates);
  const std::string id = rec.id;
  // Committed before the answer, so a GET right after the 201 finds the run.
  store_.writer()
      .submit([rec = std::move(rec)](store::RunRepository& repo) { return repo.create_run(rec); })
      .get();
  const engine::SubmitResult sr = runs_.submit(id, cfg);
  if (sr != engine::SubmitResult::accepted) {
    store_.writer().post([id](store::RunRepository& repo) {
      store::RunFinish f;
      f.status = store::RunStatus::failed;
      f.reason = "not started: the run queue was full";
      repo.finish_run(id, f);
      repo.delete_run(id);
    });
    if (sr == engine::SubmitResult::queue_full) {
      Response r = problem(503, "the run queue is full; retry later", "queue-full");
      r.set_header("Retry-After", std::to_string(options_.retry_after_s));
      return r;
    }
    return problem(500, "the run could not be started", "internal");
  }
  Response r =
      json_response(201, {{"id", id}, {"status", "queued"}, {"config", normalised}, {"links", links(id)}});
  r.set_header("Location", "/api/runs/" + id);
  return r;
}

Response Api::list_runs(const Request& req) {
  auto q = parse_query(req.query);
  if (!q) return bad_param("query", "malformed percent-escape");
  store::ListQuery lq;
  if (auto s = query_value(*q, "status"); s && !s->empty()) {
    lq.status = parse_run_status(*s);
    if (!lq.status)
      return bad_param("status",
                       "must be one of queued, running, completed, diverged, cancelled, failed, interrupted");
  }
  if (auto l = query_value(*q, "limit")) {
    auto v = parse_int(*l);
    if (!v || *v < 1 || *v > 1000) return bad_param("limit", "must be an integer in [1, 1000]");
    lq.limit = static_cast<int>(*v);
  }
  if (auto c = query_value(*q, "cursor")) {
    if (c->size() > 64) return bad_param("cursor", "is not a cursor of this server");
    lq.cursor = *c;
  }
  store::ListPage page;
  try {
    page = store_.readers().with([&](store::RunRepository& repo) { return repo.list_runs(lq); });
  } catch (const std::invalid_argument&) {
    return bad_param("cursor", "is not a cursor of this server");
  }
  json list = json::array();
  for (const auto& r : page.runs) {
    std::optional<engine::RunSnapshot> snap;
    if (!store::is_finished(r.status)) snap = runs_.snapshot(r.id);
    list.push_back(run_summary(r, snap));
  }
  return json_response(
      200, {{"runs", list}, {"next_cursor", page.next_cursor ? json(*page.next_cursor) : json(nullptr)}});
}

Response Api::get_run(const std::string& id) {
  if (auto body = finished_.get(id)) {
    Response r;
    r.body = std::move(*body);
    return r;
  }
  struct Loaded {
    store::RunRecord run;
    std::vector<store::EventRecord> events;
  };
  auto loaded = store_.readers().with([&](store::RunRepository& repo) -> std::optional<Loaded> {
    auto r = repo.get_run(id);
    if (!r) return std::nullopt;
    return Loaded{std::move(*r), repo.events(id)};
  });
  if (!loaded) return problem(404, "no run with this id", "run-not-found");
  const store::RunRecord& r = loaded->run;
  std::optional<engine::RunSnapshot> snap;
  if (!store::is_finished(r.status)) snap = runs_.snapshot(id);
  json out = {{"id", r.id},
              {"name", r.name},
              {"scenario", r.scenario},
              {"controller", r.controller},
              {"config", r.config},
              {"metrics", r.metrics ? *r.metrics : json(nullptr)},
              {"error", optional_json(r.error)},
              {"version", r.version},
              {"git_commit", r.git_commit},
              {"config_hash", r.config_hash},
              {"columns", r.columns},
              {"telemetry_rows", r.telemetry_rows},
              {"links", links(id)}};
  json timings = {{"created_at", r.created_at},
                  {"started_at", optional_json(r.started_at)},
                  {"finished_at", optional_json(r.finished_at)},
                  {"wall_s", nullptr}};
  if (r.started_at && r.finished_at) timings["wall_s"] = *r.finished_at - *r.started_at;
  out["timings"] = timings;
  overlay_live(out, r, snap);
  json events = json::array();
  if (snap && snap->events.size() >= loaded->events.size()) {
    for (const auto& e : snap->events) events.push_back(event_json(e));
  } else {
    for (const auto& e : loaded->events) events.push_back(event_json(e));
  }
  out["events"] = events;
  Response resp = json_response(200, out);
  if (store::is_finished(r.status)) finished_.put(id, resp.body);
  return resp;
}

Response Api::telemetry(const std::string& id, const Request& req) {
  auto q = parse_query(req.query);
  if (!q) return bad_param("query", "malformed percent-escape");
  std::string format = "json";
  if (auto f = query_value(*q, "format")) {
    if (*f != "json" && *f != "csv") return bad_param("format", "must be csv or json");
    format = *f;
  }
  store::TelemetryQuery tq;
  if (auto f = query_value(*q, "from")) {
    auto v = parse_double(*f);
    if (!v) return bad_param("from", "must be a number of simulated seconds");
    tq.t_from = *v;
  }
  if (auto t = query_value(*q, "to")) {
    auto v = parse_double(*t);
    if (!v) return bad_param("to", "must be a number of simulated seconds");
    tq.t_to = *v;
  }
  if (tq.t_from > tq.t_to) return bad_param("to", "must be >= from");
  if (auto e = query_value(*q, "every")) {
    auto v = parse_int(*e);
    if (!v || *v < 1 || *v > 1000000) return bad_param("every", "must be an integer in [1, 1000000]");
    tq.every = static_cast<std::size_t>(*v);
  }
  struct Loaded {
    std::vector<std::string> columns;
    store::TelemetryChunk rows;
  };
  std::optional<Response> refused;
  auto loaded = store_.readers().with([&](store::RunRepository& repo) -> std::optional<Loaded> {
    auto r = repo.get_run(id);
    if (!r) return std::nullopt;
    const std::size_t estimate = static_cast<std::size_t>(r->telemetry_rows) / tq.every * r->columns.size();
    if (estimate > options_.max_telemetry_values) {
      refused =
          problem(400, "too many rows for one response; narrow from/to or raise every", "too-many-rows");
      return Loaded{};
    }
    return Loaded{r->columns, repo.read_telemetry(id, tq)};
  });
  if (refused) return *refused;
  if (!loaded) return problem(404, "no run with this id", "run-not-found");
  Response r;
  if (format == "csv") {
    r.content_type = "text/csv; charset=utf-8";
    std::string& out = r.body;
    for (std::size_t i = 0; i < loaded->columns.size(); ++i) out += (i ? "," : "") + loaded->columns[i];
    out += '\n';
    const auto& chunk = loaded->rows;
    out.reserve(out.size() + chunk.data.size() * 20);
    for (std::size_t i = 0; i < chunk.n_rows(); ++i) {
      const auto row = chunk.row(i);
      for (std::size_t j = 0; j < row.size(); ++j) {
        if (j) out += ',';
        append_number(out, row[j], std::isnan(row[j]) ? "nan" : (row[j] > 0 ? "inf" : "-inf"));
      }
      out += '\n';
    }
    r.set_header("Content-Disposition", "attachment; filename=\"" + id + ".csv\"");
  } else {
    std::string& out = r.body;
    out = "{\"columns\":" + json(loaded->columns).dump() + ",\"rows\":";
    append_rows_json(out, loaded->rows.data, loaded->rows.n_cols);
    out += '}';
  }
  return r;
}

Response Api::command(const std::string& id, const Request& req, Done& done, bool& deferred) {
  json doc;
  if (auto err = parse_body(req, doc)) return *err;
  if (!doc.is_object())
    return problem(400, "the command must be a JSON object", "invalid-command", {{"", "must be an object"}});
  engine::CommandParse parsed = engine::parse_command(doc, false);
  if (!parsed.command) {
    std::string detail;
    for (const auto& e : parsed.errors) detail += (detail.empty() ? "" : "; ") + e.message();
    if (detail.empty()) detail = "invalid command";
    return problem(400, detail, "invalid-command", parsed.errors);
  }
  auto snap = runs_.snapshot(id);
  if (!snap || !is_live_status(snap->status)) {
    const bool exists =
        store_.readers().with([&](store::RunRepository& repo) { return repo.get_status(id).has_value(); });
    if (!exists) return problem(404, "no run with this id", "run-not-found");
    return problem(409, "the run is not live: commands go to queued or running runs", "run-not-live");
  }
  auto shared_done = std::make_shared<Done>(std::move(done));
  std::optional<std::string> origin = cors_origin(req);
  auto reply = [shared_done, origin](const json& msg) {
    Response r;
    if (msg.value("type", "") == "ack") {
      r = json_response(200, msg);
    } else {
      r = problem(422, msg.value("detail", std::string("command refused")), "command-refused");
      json p = json::parse(r.body);
      if (msg.contains("id")) p["id"] = msg["id"];
      r.body = dump(p);
    }
    if (origin) {
      r.set_header("Access-Control-Allow-Origin", *origin);
      r.set_header("Vary", "Origin");
    }
    (*shared_done)(std::move(r));
  };
  if (!runs_.command(id, std::move(*parsed.command), reply)) {
    done = std::move(*shared_done);
    return problem(409, "the run is not live: commands go to queued or running runs", "run-not-live");
  }
  deferred = true;
  return {};
}

Response Api::cancel(const std::string& id) {
  if (runs_.cancel(id))
    return json_response(202, {{"id", id}, {"status", "cancelling"}, {"links", links(id)}});
  const auto status = store_.readers().with([&](store::RunRepository& repo) { return repo.get_status(id); });
  if (!status) return problem(404, "no run with this id", "run-not-found");
  return problem(409, std::string("the run is already ") + store::to_string(*status), "run-finished");
}

Response Api::delete_run(const std::string& id) {
  if (auto snap = runs_.snapshot(id); snap && is_live_status(snap->status))
    return problem(409, "the run is still live: cancel it first", "run-live");
  const store::DeleteResult d =
      store_.writer().submit([id](store::RunRepository& repo) { return repo.delete_run(id); }).get();
  switch (d) {
    case store::DeleteResult::deleted: {
      finished_.erase(id);
      Response r;
      r.status = 204;
      r.content_type.clear();
      return r;
    }
    case store::DeleteResult::not_found:
      return problem(404, "no run with this id", "run-not-found");
    case store::DeleteResult::not_finished:
      return problem(409, "the run is still live: cancel it first", "run-live");
  }
  return problem(500, "internal error", "internal");
}

Response Api::compare(const Request& req) {
  auto q = parse_query(req.query);
  if (!q) return bad_param("query", "malformed percent-escape");
  const auto ids_text = query_value(*q, "ids");
  if (!ids_text || ids_text->empty()) return bad_param("ids", "give run ids, comma-separated");
  std::vector<std::string> ids;
  std::size_t start = 0;
  while (start <= ids_text->size()) {
    std::size_t comma = ids_text->find(',', start);
    if (comma == std::string::npos) comma = ids_text->size();
    std::string one = ids_text->substr(start, comma - start);
    if (!one.empty()) ids.push_back(std::move(one));
    start = comma + 1;
  }
  if (ids.empty()) return bad_param("ids", "give run ids, comma-separated");
  if (ids.size() > kMaxCompareIds)
    return bad_param("ids", "at most " + std::to_string(kMaxCompareIds) + " runs");
  std::vector<config::FieldError> missing;
  std::vector<store::RunRecord> records;
  store_.readers().with([&](store::RunRepository& repo) {
    for (std::size_t i = 0; i < ids.size(); ++i) {
      std::optional<store::RunRecord> r;
      if (store::is_valid_run_id(ids[i])) r = repo.get_run(ids[i]);
      if (!r)
        missing.push_back({"", "ids[" + std::to_string(i) + "]: no run with this id"});
      else
        records.push_back(std::move(*r));
    }
  });
  if (!missing.empty()) return problem(404, "some runs do not exist", "run-not-found", missing);
  json runs = json::array();
  json table = json::object();  // "rmse/x": [v per run]
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    runs.push_back({{"id", r.id},
                    {"name", r.name},
                    {"scenario", r.scenario},
                    {"controller", r.controller},
                    {"status", store::to_string(r.status)},
                    {"metrics", r.metrics ? *r.metrics : json(nullptr)}});
    if (!r.metrics) continue;
    const json flat = r.metrics->flatten();
    for (auto it = flat.begin(); it != flat.end(); ++it) {
      json& col = table[it.key().substr(1)];
      if (!col.is_array()) col = json::array();
      while (col.size() < i) col.push_back(nullptr);
      col.push_back(*it);
    }
  }
  for (auto it = table.begin(); it != table.end(); ++it)
    while (it->size() < records.size()) it->push_back(nullptr);
  return json_response(200, {{"ids", ids}, {"runs", runs}, {"metrics", table}});
}

Response Api::prometheus() {
  std::string out;
  const engine::EngineStats s = runs_.stats();
  const auto counts =
      store_.readers().with([](store::RunRepository& repo) { return repo.count_by_status(); });
  out += "# HELP octosim_runs Runs in the database, by status.\n# TYPE octosim_runs gauge\n";
  for (const auto& [status, n] : counts)
    out +=
        std::string("octosim_runs{status=\"") + store::to_string(status) + "\"} " + std::to_string(n) + "\n";
  auto gauge = [&](const char* name, const char* help, const std::string& value) {
    out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " gauge\n" + name + " " + value +
           "\n";
  };
  gauge("octosim_queue_depth", "Runs waiting for a worker.", std::to_string(s.queued));
  gauge("octosim_active_runs", "Runs being advanced.", std::to_string(s.active));
  gauge("octosim_workers", "Worker threads.", std::to_string(s.workers));
  gauge("octosim_busy_workers", "Worker threads busy now.", std::to_string(s.busy_workers));
  std::string sps;
  append_number(sps, s.steps_per_second, "0");
  gauge("octosim_steps_per_second", "Control steps per second, recent average over all runs.", sps);
  gauge("octosim_viewers", "Viewers subscribed to live runs.", std::to_string(s.viewers));
  out +=
      "# HELP octosim_steps_total Control steps simulated since start.\n# TYPE octosim_steps_total counter\n";
  out += "octosim_steps_total " + std::to_string(s.total_steps) + "\n";
  const store::WriterStats ws = store_.writer().stats();
  gauge("octosim_store_queue", "Jobs waiting for the store writer.", std::to_string(ws.queued));
  out +=
      "# HELP octosim_store_jobs_failed_total Store writes that failed.\n# TYPE "
      "octosim_store_jobs_failed_total counter\n";
  out += "octosim_store_jobs_failed_total " + std::to_string(ws.jobs_failed) + "\n";
  metrics_.append_prometheus(out);
  Response r;
  r.content_type = "text/plain; version=0.0.4; charset=utf-8";
  r.body = std::move(out);
  return r;
}

Response Api::openapi() {
  Response r;
  r.body = openapi_text_;
  return r;
}

}  // namespace octosim::http
