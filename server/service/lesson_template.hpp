#pragma once
/// The answers' template language (lessons/README.md): text with {…} placeholders over a
/// lesson's runs, filled in by the dashboard from the student's own runs. The server only checks
/// a template when a lesson is loaded, so that a teacher's typo is reported with its file and
/// field instead of showing up as a blank in a student's answer. No expression is ever evaluated
/// here or in the browser: a placeholder is a path, an optional function of paths and a unit.

#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace octosim::service {

/// The functions a placeholder may apply, the units it may show, the first field of a path.
const std::vector<std::string>& template_functions();
const std::vector<std::string>& template_units();
const std::vector<std::string>& template_roots();

/// What is wrong with `text` ("{it2.metrics.rmse.x|mm" has no closing brace, "pid2" is not a
/// run of this lesson, ...), one sentence per problem; empty when it is a valid template. `runs`
/// are the lesson's run keys.
std::vector<std::string> check_template(std::string_view text, const std::set<std::string>& runs);

}  // namespace octosim::service
