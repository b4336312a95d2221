#pragma once
/// The lessons (lessons/README.md): guided experiments as data files, one JSON document per
/// lesson in a folder, read once when the server starts. Each is checked as a whole (its runs'
/// configs through config::parse_run_config, its answers through check_template); a broken file
/// is reported (file, JSON Pointer, why) and left out, never taking the others or the server down.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "config/run_config_json.hpp"

namespace octosim::service {

struct Lesson {
  std::string id;  // the file's name without .json
  std::string title;
  std::string goal;
  double order = 0;
  nlohmann::json body;  // the document as served: the file's fields, each run's complete config added
};

struct LessonProblem {
  std::string file;     // its name in the folder ("gust.json")
  std::string pointer;  // in the file (RFC 6901), "" for the whole document
  std::string detail;
  std::string message() const { return file + (pointer.empty() ? "" : " " + pointer) + ": " + detail; }
};

struct LessonCatalogue {
  std::vector<Lesson> lessons;  // by order, then id
  std::vector<LessonProblem> problems;
  const Lesson* find(std::string_view id) const;
};

/// The problems of one lesson document whose file is `<id>.json` (empty: it is a lesson);
/// `complete` receives the served body (runs with their complete configs) when it is.
std::vector<config::FieldError> check_lesson(const nlohmann::json& doc, std::string_view id,
                                             nlohmann::json* complete = nullptr);

/// Every *.json of `dir` (not below it). A missing folder is no lessons and no problem.
LessonCatalogue load_lessons(const std::filesystem::path& dir);

}  // namespace octosim::service
