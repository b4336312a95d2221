// The lessons: GET /api/lessons (the list, and the files left out with why) and
// GET /api/lessons/{id} (one lesson as the dashboard reads it). Both bodies are built once: the
// catalogue is read when the server starts (lessons/README.md).
#include <map>
#include <nlohmann/json.hpp>

#include "http/api.hpp"
#include "http/api_support.hpp"
#include "http/problem.hpp"
#include "service/lesson_catalogue.hpp"

namespace octosim::http {

using nlohmann::json;

void add_lesson_routes(Router& router, const service::LessonCatalogue& catalogue) {
  json list = json::array();
  auto bodies = std::make_shared<std::map<std::string, std::string, std::less<>>>();
  for (const auto& l : catalogue.lessons) {
    list.push_back({{"id", l.id}, {"title", l.title}, {"goal", l.goal}, {"order", l.order}});
    (*bodies)[l.id] = json_response(200, l.body).body;
  }
  json problems = json::array();
  for (const auto& p : catalogue.problems)
    problems.push_back({{"file", p.file}, {"pointer", p.pointer}, {"detail", p.detail}});
  const std::string list_body = json_response(200, {{"lessons", list}, {"problems", problems}}).body;
  router.add("GET", "/api/lessons", [list_body](const Request&, const RouteParams&, Done done) {
    Response r;
    r.body = list_body;
    done(std::move(r));
  });
  router.add("GET", "/api/lessons/{id}", [bodies](const Request&, const RouteParams& params, Done done) {
    const std::string& id = params["id"];
    const auto it = bodies->find(id);
    if (it == bodies->end()) {
      const std::string named = id.size() <= 64 ? " " + id : "";  // a long id is not echoed back
      return done(problem(404, "no lesson" + named + " (GET /api/lessons lists them)", "not-found"));
    }
    Response r;
    r.body = it->second;
    done(std::move(r));
  });
}

}  // namespace octosim::http
