#include "service/lesson_catalogue.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "service/lesson_template.hpp"

namespace octosim::service {

using config::FieldError;
using nlohmann::json;

namespace {

constexpr std::size_t kMaxRuns = 8, kMaxKnobs = 8, kMaxWatch = 12, kQuestions = 3;
constexpr std::uintmax_t kMaxFileBytes = 256 * 1024;

struct Checker {
  std::vector<FieldError> errors;

  void add(std::string pointer, std::string detail) {
    errors.push_back({std::move(pointer), std::move(detail)});
  }

  // Fields are required unless `optional`; every other key is an error (a misspelt field would
  // otherwise be silently missing from the lesson).
  bool only(const json& obj, const std::string& at, std::initializer_list<const char*> known) {
    if (!obj.is_object()) {
      add(at, "must be an object, got " + config::describe_json(obj));
      return false;
    }
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      if (std::none_of(known.begin(), known.end(), [&](const char* k) { return it.key() == k; }))
        add(at + "/" + config::escape_pointer_token(it.key()), "unknown field");
    }
    return true;
  }

  const json* text(const json& obj, const std::string& at, const char* key, std::size_t max,
                   bool optional = false) {
    const std::string p = at + "/" + key;
    if (!obj.contains(key)) {
      if (!optional) add(p, "missing (a text)");
      return nullptr;
    }
    const json& v = obj[key];
    if (!v.is_string()) {
      add(p, "must be a text, got " + config::describe_json(v));
      return nullptr;
    }
    const auto& s = v.get_ref<const std::string&>();
    if (s.find_first_not_of(" \t\r\n") == std::string::npos) add(p, "must not be empty");
    if (s.size() > max)
      add(p, "must be at most " + std::to_string(max) + " bytes, got " + std::to_string(s.size()));
    return &v;
  }

  const json* list(const json& obj, const std::string& at, const char* key, std::size_t lo, std::size_t hi) {
    const std::string p = at + "/" + key;
    if (!obj.contains(key)) {
      if (lo > 0) add(p, "missing (a list)");
      return nullptr;
    }
    const json& v = obj[key];
    if (!v.is_array()) {
      add(p, "must be a list, got " + config::describe_json(v));
      return nullptr;
    }
    if (v.size() < lo || v.size() > hi)
      add(p, lo == hi ? "must have exactly " + std::to_string(lo) + " items, got " + std::to_string(v.size())
                      : "must have " + std::to_string(lo) + " to " + std::to_string(hi) + " items, got " +
                            std::to_string(v.size()));
    return &v;
  }
};

// A name: a first character `first` accepts, then up to max - 1 that `rest` accepts. Plain
// character tests rather than <regex>: GCC 12 warns falsely inside std::regex at -O1 (ASan build).
bool is_name(std::string_view s, std::size_t max, bool (*first)(char), bool (*rest)(char)) {
  if (s.empty() || s.size() > max || !first(s[0])) return false;
  for (char ch : s.substr(1))
    if (!rest(ch)) return false;
  return true;
}
bool lower(char ch) {
  return ch >= 'a' && ch <= 'z';
}
bool digit(char ch) {
  return ch >= '0' && ch <= '9';
}
bool id_first(char ch) {
  return lower(ch) || digit(ch);
}
bool id_rest(char ch) {
  return lower(ch) || digit(ch) || ch == '_' || ch == '-';
}
bool key_rest(char ch) {
  return lower(ch) || digit(ch) || ch == '_';
}
bool panel_rest(char ch) {
  return lower(ch) || (ch >= 'A' && ch <= 'Z') || digit(ch) || ch == '-';
}
bool is_id(std::string_view s) {
  return is_name(s, 64, id_first, id_rest);
}
bool is_key(std::string_view s) {
  return is_name(s, 32, lower, key_rest);
}
bool is_panel(std::string_view s) {
  return is_name(s, 64, lower, panel_rest);
}

}  // namespace

std::vector<FieldError> check_lesson(const json& doc, std::string_view id, json* complete) {
  Checker c;
  if (!c.only(doc, "", {"title", "order", "goal", "runs", "knobs", "watch", "questions"})) return c.errors;
  if (!is_id(id))
    c.add("",
          "the file's name (without .json) is the lesson's id: lower-case letters, digits, - and _, got \"" +
              std::string(id) + "\"");
  c.text(doc, "", "title", 120);
  c.text(doc, "", "goal", 600);
  if (doc.contains("order") && !doc["order"].is_number())
    c.add("/order", "must be a number (the place in the list), got " + config::describe_json(doc["order"]));

  json served = doc;
  std::set<std::string> keys;
  std::vector<json> resolved;  // by run index
  if (const json* runs = c.list(doc, "", "runs", 1, kMaxRuns)) {
    for (std::size_t i = 0; i < runs->size(); ++i) {
      const std::string at = "/runs/" + std::to_string(i);
      const json& run = (*runs)[i];
      resolved.push_back(json());
      if (!c.only(run, at, {"key", "label", "config"})) continue;
      if (const json* k = c.text(run, at, "key", 32)) {
        const auto& key = k->get_ref<const std::string&>();
        if (!is_key(key))
          c.add(at + "/key",
                "must start with a lower-case letter, then letters, digits or _, got \"" + key + "\"");
        else if (!keys.insert(key).second)
          c.add(at + "/key", "\"" + key + "\" is the key of an earlier run");
      }
      c.text(run, at, "label", 80);
      if (!run.contains("config")) {
        c.add(at + "/config", "missing (the run's config: a scenario and the fields it changes)");
        continue;
      }
      const auto parsed = config::parse_run_config(run["config"]);
      for (const auto& e : parsed.errors) c.add(at + "/config" + e.pointer, e.detail);
      if (parsed.ok()) resolved.back() = served["runs"][i]["complete"] = config::to_json(*parsed.config);
    }
  }
  if (const json* knobs = c.list(doc, "", "knobs", 0, kMaxKnobs)) {
    for (std::size_t i = 0; i < knobs->size(); ++i) {
      const std::string at = "/knobs/" + std::to_string(i);
      const json& knob = (*knobs)[i];
      if (!c.only(knob, at, {"run", "pointer", "label"})) continue;
      c.text(knob, at, "label", 80);
      const json* run = c.text(knob, at, "run", 32);
      const json* ptr = c.text(knob, at, "pointer", 200);
      if (!run || !ptr) continue;
      const auto& key = run->get_ref<const std::string&>();
      if (!keys.contains(key)) {
        c.add(at + "/run", "\"" + key + "\" is not a run of this lesson");
        continue;
      }
      const auto& p = ptr->get_ref<const std::string&>();
      std::size_t r = 0;
      const json& runs = doc.at("runs");
      while (r < runs.size() && !(runs[r].is_object() && runs[r].contains("key") && runs[r]["key"] == key))
        ++r;
      const json& full = resolved[r];
      if (full.is_null()) continue;  // its config's own errors are reported
      try {
        const json::json_pointer jp(p);
        if (!full.contains(jp))
          c.add(at + "/pointer",
                "\"" + p + "\" is not a field of the run's config (docs/config-reference.md)");
        else if (!full[jp].is_number())
          c.add(at + "/pointer",
                "\"" + p + "\" must name a number, it is " + config::describe_json(full[jp]));
        else
          served["knobs"][i]["value"] = full[jp];
      } catch (const json::exception&) {
        c.add(at + "/pointer", "\"" + p + "\" is not a JSON Pointer (/controller/pid/x/kp)");
      }
    }
  }
  if (const json* watch = c.list(doc, "", "watch", 1, kMaxWatch)) {
    for (std::size_t i = 0; i < watch->size(); ++i) {
      const json& w = (*watch)[i];
      if (!w.is_string() || !is_panel(w.get<std::string>()))
        c.add("/watch/" + std::to_string(i),
              "must be a dashboard panel's name (plot-position, details, ...), got " +
                  config::describe_json(w));
    }
  }
  if (const json* qs = c.list(doc, "", "questions", kQuestions, kQuestions)) {
    for (std::size_t i = 0; i < qs->size(); ++i) {
      const std::string at = "/questions/" + std::to_string(i);
      const json& q = (*qs)[i];
      if (!c.only(q, at, {"question", "answer"})) continue;
      c.text(q, at, "question", 400);
      if (const json* a = c.text(q, at, "answer", 1200))
        for (const auto& why : check_template(a->get_ref<const std::string&>(), keys))
          c.add(at + "/answer", why);
    }
  }
  if (c.errors.empty() && complete) {
    served["id"] = std::string(id);
    if (!served.contains("knobs")) served["knobs"] = json::array();
    *complete = std::move(served);
  }
  return c.errors;
}

const Lesson* LessonCatalogue::find(std::string_view id) const {
  for (const auto& l : lessons)
    if (l.id == id) return &l;
  return nullptr;
}

LessonCatalogue load_lessons(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  LessonCatalogue cat;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return cat;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto& path : files) {
    const std::string file = path.filename().string();
    std::error_code size_ec;
    const auto size = fs::file_size(path, size_ec);
    if (size_ec || size > kMaxFileBytes) {
      cat.problems.push_back({file, "",
                              size_ec ? "cannot be read: " + size_ec.message()
                                      : "is over " + std::to_string(kMaxFileBytes / 1024) + " KiB"});
      continue;
    }
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (!in && !in.eof()) {
      cat.problems.push_back({file, "", "cannot be read"});
      continue;
    }
    json doc;
    if (auto err = config::parse_json_text(text.str(), 32, doc)) {
      cat.problems.push_back({file, err->pointer, "is not JSON: " + err->detail});
      continue;
    }
    Lesson lesson;
    lesson.id = path.stem().string();
    const auto errors = check_lesson(doc, lesson.id, &lesson.body);
    if (!errors.empty()) {
      for (const auto& e : errors) cat.problems.push_back({file, e.pointer, e.detail});
      continue;
    }
    lesson.title = doc["title"].get<std::string>();
    lesson.goal = doc["goal"].get<std::string>();
    lesson.order = doc.value("order", 1000.0);
    cat.lessons.push_back(std::move(lesson));
  }
  std::stable_sort(cat.lessons.begin(), cat.lessons.end(), [](const Lesson& a, const Lesson& b) {
    return a.order != b.order ? a.order < b.order : a.id < b.id;
  });
  return cat;
}

}  // namespace octosim::service
