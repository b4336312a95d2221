#include "service/lesson_template.hpp"

#include <algorithm>
#include <cctype>

namespace octosim::service {

namespace {

bool listed(const std::vector<std::string>& list, std::string_view s) {
  return std::find(list.begin(), list.end(), s) != list.end();
}

std::string joined(const std::vector<std::string>& list) {
  std::string out;
  for (const auto& s : list) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = s.find(sep, start);
    out.push_back(s.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) return out;
    start = at + 1;
  }
}

bool is_segment(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

// One path: run.root.field..., where events.KIND.{t,detail,count} and status/sim_time stand alone.
void check_path(std::string_view path, const std::set<std::string>& runs, const std::string& where,
                std::vector<std::string>& out) {
  const auto segs = split(path, '.');
  for (const auto s : segs) {
    if (!is_segment(s)) {
      out.push_back(where + ": \"" + std::string(path) +
                    "\" is not a path (run.field.field..., letters, digits and _ between the dots)");
      return;
    }
  }
  const std::string run(segs[0]);
  if (!runs.contains(run)) {
    std::string names;
    for (const auto& r : runs) names += (names.empty() ? "" : ", ") + r;
    out.push_back(where + ": \"" + run + "\" is not a run of this lesson (its runs: " + names + ")");
    return;
  }
  if (segs.size() < 2) {
    out.push_back(where + ": \"" + std::string(path) + "\" names a run but no field of it");
    return;
  }
  const std::string root(segs[1]);
  if (!listed(template_roots(), root)) {
    out.push_back(where + ": \"" + root + "\" is not a field a template may read (one of " +
                  joined(template_roots()) + ")");
    return;
  }
  if ((root == "status" || root == "sim_time") && segs.size() != 2)
    out.push_back(where + ": " + root + " has no fields below it");
  if (root == "events" && (segs.size() != 4 || !listed({"t", "detail", "count"}, segs[3])))
    out.push_back(where + ": events are read as " + run + ".events.KIND.t, .detail or .count");
  if ((root == "metrics" || root == "config" || root == "event_counts") && segs.size() < 3)
    out.push_back(where + ": " + root + " needs a field below it");
}

void check_placeholder(std::string_view body, const std::set<std::string>& runs, const std::string& where,
                       std::vector<std::string>& out) {
  std::string_view unit;
  if (const auto bar = body.find('|'); bar != std::string_view::npos) {
    unit = body.substr(bar + 1);
    body = body.substr(0, bar);
    if (!listed(template_units(), unit)) {
      out.push_back(where + ": \"" + std::string(unit) + "\" is not a unit (one of " +
                    joined(template_units()) + ")");
      return;
    }
  }
  std::string_view fn;
  if (const auto colon = body.find(':'); colon != std::string_view::npos) {
    fn = body.substr(0, colon);
    body = body.substr(colon + 1);
    if (!listed(template_functions(), fn)) {
      out.push_back(where + ": \"" + std::string(fn) + "\" is not a function (one of " +
                    joined(template_functions()) + ")");
      return;
    }
  }
  const auto paths = split(body, ',');
  const std::size_t n = paths.size();
  if (fn.empty() && n != 1) out.push_back(where + ": several paths need a function (ratio:a,b, ...)");
  if ((fn == "ratio" || fn == "diff" || fn == "pct" || fn == "cmp") && n != 2)
    out.push_back(where + ": " + std::string(fn) + " takes two paths, got " + std::to_string(n));
  if ((fn == "lowest" || fn == "highest") && n < 2)
    out.push_back(where + ": " + std::string(fn) + " takes two paths or more, got " + std::to_string(n));
  if (!unit.empty() && fn != "" && fn != "diff")
    out.push_back(where + ": " + std::string(fn) + " shows no unit (" + std::string(fn) +
                  (fn == "ratio" ? " is a factor ×"
                   : fn == "pct" ? " is in %"
                                 : " answers with words") +
                  ")");
  for (const auto p : paths) check_path(p, runs, where, out);
}

}  // namespace

const std::vector<std::string>& template_functions() {
  static const std::vector<std::string> list = {"ratio", "diff", "pct", "cmp", "lowest", "highest"};
  return list;
}

const std::vector<std::string>& template_units() {
  static const std::vector<std::string> list = {"m",    "cm",  "mm", "s", "ms", "rad",
                                                "mrad", "deg", "%",  "N", "kg"};
  return list;
}

const std::vector<std::string>& template_roots() {
  static const std::vector<std::string> list = {"metrics",      "config", "events",
                                                "event_counts", "status", "sim_time"};
  return list;
}

std::vector<std::string> check_template(std::string_view text, const std::set<std::string>& runs) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if ((c == '{' || c == '}') && i + 1 < text.size() && text[i + 1] == c) {
      i += 2;  // {{ and }} are literal braces
      continue;
    }
    if (c == '}') {
      out.push_back("character " + std::to_string(i) + ": a } without its { (write }} for a brace)");
      ++i;
      continue;
    }
    if (c != '{') {
      ++i;
      continue;
    }
    const std::size_t end = text.find('}', i + 1);
    const std::string where = "character " + std::to_string(i);
    if (end == std::string_view::npos) {
      out.push_back(where + ": a { without its } (write {{ for a brace)");
      break;
    }
    const std::string_view body = text.substr(i + 1, end - i - 1);
    if (body.find('{') != std::string_view::npos)
      out.push_back(where + ": a { inside a placeholder");
    else if (body.empty())
      out.push_back(where + ": an empty placeholder {}");
    else
      check_placeholder(body, runs, where + " {" + std::string(body) + "}", out);
    i = end + 1;
  }
  return out;
}

}  // namespace octosim::service
