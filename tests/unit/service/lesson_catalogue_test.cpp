#include "service/lesson_catalogue.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "service/lesson_template.hpp"

namespace octosim::service {
namespace {

using nlohmann::json;
const std::set<std::string> kRuns = {"it2", "pid"};

bool says(const std::vector<std::string>& problems, const std::string& part) {
  for (const auto& p : problems)
    if (p.find(part) != std::string::npos) return true;
  return false;
}

TEST(LessonTemplate, AcceptsPathsFunctionsUnitsAndLiteralBraces) {
  EXPECT_TRUE(check_template("plain text, no placeholder", kRuns).empty());
  EXPECT_TRUE(check_template("x {it2.metrics.rmse.x|mm}, {{braces}}", kRuns).empty());
  EXPECT_TRUE(
      check_template(
          "{ratio:pid.metrics.rmse.x,it2.metrics.rmse.x} {diff:pid.metrics.rmse.x,it2.metrics.rmse.x|mm}",
          kRuns)
          .empty());
  EXPECT_TRUE(
      check_template("{lowest:it2.metrics.rmse.x,pid.metrics.rmse.x} {cmp:it2.status,pid.status}", kRuns)
          .empty());
  EXPECT_TRUE(check_template("{it2.events.fault.t|s} {it2.events.fault.count} {it2.event_counts.gust}", kRuns)
                  .empty());
  EXPECT_TRUE(check_template("{it2.metrics.estimation.nees_mean_bounds.0}", kRuns).empty());
}

TEST(LessonTemplate, NamesWhatIsWrong) {
  EXPECT_TRUE(says(check_template("{it2.metrics.rmse.x|mm", kRuns), "a { without its }"));
  EXPECT_TRUE(says(check_template("a } alone", kRuns), "a } without its {"));
  EXPECT_TRUE(says(check_template("{}", kRuns), "empty placeholder"));
  EXPECT_TRUE(says(check_template("{smc.metrics.rmse.x}", kRuns),
                   "\"smc\" is not a run of this lesson (its runs: it2, pid)"));
  EXPECT_TRUE(says(check_template("{it2.metrics.rmse.x|furlong}", kRuns), "\"furlong\" is not a unit"));
  EXPECT_TRUE(says(check_template("{max:it2.metrics.rmse.x,pid.metrics.rmse.x}", kRuns),
                   "\"max\" is not a function"));
  EXPECT_TRUE(says(check_template("{ratio:it2.metrics.rmse.x}", kRuns), "ratio takes two paths, got 1"));
  EXPECT_TRUE(says(check_template("{lowest:it2.metrics.rmse.x}", kRuns), "lowest takes two paths or more"));
  EXPECT_TRUE(says(check_template("{it2.metrics.rmse.x,pid.metrics.rmse.x}", kRuns),
                   "several paths need a function"));
  EXPECT_TRUE(
      says(check_template("{ratio:it2.metrics.rmse.x,pid.metrics.rmse.x|mm}", kRuns), "shows no unit"));
  EXPECT_TRUE(
      says(check_template("{it2.timings.wall_s}", kRuns), "\"timings\" is not a field a template may read"));
  EXPECT_TRUE(says(check_template("{it2.events.fault}", kRuns), "events are read as"));
  EXPECT_TRUE(says(check_template("{it2.metrics}", kRuns), "metrics needs a field below it"));
  EXPECT_TRUE(says(check_template("{it2.metrics.rmse[0]}", kRuns), "is not a path"));
  EXPECT_TRUE(says(check_template("{it2}", kRuns), "names a run but no field"));
  // Where: the placeholder's place in the text.
  EXPECT_TRUE(says(check_template("abc {pidd.metrics.rmse.x}", kRuns), "character 4 {pidd.metrics.rmse.x}"));
}

json lesson() {
  return json::parse(R"({
    "title": "t", "goal": "g", "order": 2,
    "runs": [{"key": "it2", "label": "IT2", "config": {"scenario": "hover"}},
             {"key": "pid", "label": "PID", "config": {"scenario": "hover", "controller": {"type": "pid"}}}],
    "knobs": [{"run": "pid", "pointer": "/controller/pid/x/kp", "label": "kp"}],
    "watch": ["plot-position"],
    "questions": [{"question": "a", "answer": "{it2.metrics.rmse.x|mm}"}, {"question": "b", "answer": "c"},
                  {"question": "d", "answer": "{lowest:it2.metrics.rmse.y,pid.metrics.rmse.y}"}]
  })");
}

std::vector<std::string> pointers(const std::vector<config::FieldError>& errors) {
  std::vector<std::string> out;
  for (const auto& e : errors) out.push_back(e.pointer);
  return out;
}

TEST(LessonCatalogue, AValidLessonIsServedWithCompleteConfigsAndKnobValues) {
  json served;
  const auto errors = check_lesson(lesson(), "gust", &served);
  ASSERT_TRUE(errors.empty()) << errors[0].message();
  EXPECT_EQ(served["id"], "gust");
  EXPECT_EQ(served["runs"][1]["complete"]["controller"]["type"], "pid");
  EXPECT_EQ(served["runs"][0]["complete"]["duration"], 20.0);  // the hover preset's
  EXPECT_EQ(served["knobs"][0]["value"], served["runs"][1]["complete"]["controller"]["pid"]["x"]["kp"]);
}

TEST(LessonCatalogue, EachErrorNamesItsField) {
  json l = lesson();
  l["runs"][0]["config"]["plant"] = {{"mass", -1}};
  l["runs"][1]["key"] = "it2";
  l["knobs"][0]["pointer"] = "/controller/type";
  l["watch"][0] = "Not a panel!";
  l["questions"].erase(1);
  l["colour"] = "red";
  const auto p = pointers(check_lesson(l, "x"));
  for (const char* want : {"/runs/0/config/plant/mass", "/runs/1/key", "/watch/0", "/questions", "/colour"})
    EXPECT_NE(std::find(p.begin(), p.end(), want), p.end()) << want;
  json m = lesson();
  m["knobs"][0]["pointer"] = "/controller/type";
  const auto e = check_lesson(m, "x");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].pointer, "/knobs/0/pointer");
  EXPECT_NE(e[0].detail.find("must name a number"), std::string::npos);
  EXPECT_FALSE(check_lesson(lesson(), "Bad Name").empty());
  EXPECT_EQ(pointers(check_lesson(json::array(), "x")), std::vector<std::string>{""});
}

TEST(LessonCatalogue, LoadsAFolderLeavingBrokenFilesOutAndNamingThem) {
  const auto dir = std::filesystem::temp_directory_path() / ("octosim-lessons-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto write = [&](const char* name, const std::string& text) { std::ofstream(dir / name) << text; };
  json later = lesson();
  later["order"] = 5;
  write("b-later.json", later.dump());
  write("a-sooner.json", lesson().dump());
  json broken = lesson();
  broken["questions"][0]["answer"] = "{nope.metrics.rmse.x}";
  write("broken.json", broken.dump());
  write("half.json", "{\"title\": ");
  write("notes.txt", "not a lesson");
  const LessonCatalogue cat = load_lessons(dir);
  std::filesystem::remove_all(dir);
  ASSERT_EQ(cat.lessons.size(), 2u);
  EXPECT_EQ(cat.lessons[0].id, "a-sooner");  // order 2 before 5
  EXPECT_EQ(cat.lessons[1].id, "b-later");
  EXPECT_NE(cat.find("b-later"), nullptr);
  EXPECT_EQ(cat.find("broken"), nullptr);
  ASSERT_EQ(cat.problems.size(), 2u);
  EXPECT_EQ(cat.problems[0].file, "broken.json");
  EXPECT_EQ(cat.problems[0].pointer, "/questions/0/answer");
  EXPECT_EQ(cat.problems[1].file, "half.json");
  EXPECT_NE(cat.problems[1].detail.find("is not JSON"), std::string::npos);
  EXPECT_TRUE(load_lessons(dir / "missing").lessons.empty());
  EXPECT_TRUE(load_lessons(dir / "missing").problems.empty());
}

}  // namespace
}  // namespace octosim::service
