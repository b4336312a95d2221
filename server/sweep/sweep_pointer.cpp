#include "sweep/sweep_pointer.hpp"

namespace octosim::sweep {

using nlohmann::json;

std::optional<std::vector<std::string>> split_pointer(const std::string& p, std::string& why) {
  if (p.empty() || p[0] != '/') {
    why = "must be a JSON Pointer into the run config, starting with \"/\"";
    return std::nullopt;
  }
  std::vector<std::string> tokens;
  std::string cur;
  for (std::size_t i = 1; i <= p.size(); ++i) {
    if (i == p.size() || p[i] == '/') {
      if (cur.empty()) {
        why = "has an empty step (\"//\" or a trailing \"/\")";
        return std::nullopt;
      }
      tokens.push_back(std::move(cur));
      cur.clear();
      continue;
    }
    if (p[i] == '~') {
      if (i + 1 < p.size() && (p[i + 1] == '0' || p[i + 1] == '1')) {
        cur += p[i + 1] == '0' ? '~' : '/';
        ++i;
        continue;
      }
      why = "has a \"~\" that is not \"~0\" or \"~1\"";
      return std::nullopt;
    }
    cur += p[i];
  }
  return tokens;
}

namespace {

/// A list index token: digits without a leading zero.
std::optional<std::size_t> list_index(const std::string& t) {
  if (t.empty() || t.size() > 9 || (t.size() > 1 && t[0] == '0')) return std::nullopt;
  std::size_t v = 0;
  for (char ch : t) {
    if (ch < '0' || ch > '9') return std::nullopt;
    v = v * 10 + static_cast<std::size_t>(ch - '0');
  }
  return v;
}

std::string join_pointer(const std::vector<std::string>& tokens, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += "/" + config::escape_pointer_token(tokens[i]);
  return out;
}

}  // namespace

std::optional<config::FieldError> set_at(json& doc, const json* expanded,
                                         const std::vector<std::string>& tokens, const json& value) {
  json* node = &doc;
  const json* norm = expanded;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string& tok = tokens[i];
    const bool last = i + 1 == tokens.size();
    if (node->is_null()) *node = json::object();
    if (node->is_object()) {
      const json* next_norm = nullptr;
      if (norm && norm->is_object())
        if (auto it = norm->find(tok); it != norm->end()) next_norm = &*it;
      if (last) {
        (*node)[tok] = value;
        return std::nullopt;
      }
      if (!node->contains(tok)) {
        if (next_norm && next_norm->is_array())
          (*node)[tok] = *next_norm;
        else
          (*node)[tok] = json::object();
      }
      node = &(*node)[tok];
      norm = next_norm;
    } else if (node->is_array()) {
      const auto idx = list_index(tok);
      const std::string here = join_pointer(tokens, i);
      if (!idx) return config::FieldError{here, "is a list: \"" + tok + "\" is not an index (0, 1, ...)"};
      if (*idx >= node->size())
        return config::FieldError{here, "has " + std::to_string(node->size()) + " items: there is no item " +
                                            tok + " to set (give the list in base)"};
      if (last) {
        (*node)[*idx] = value;
        return std::nullopt;
      }
      norm = norm && norm->is_array() && *idx < norm->size() ? &(*norm)[*idx] : nullptr;
      node = &(*node)[*idx];
    } else {
      return config::FieldError{join_pointer(tokens, i), std::string("is a ") + node->type_name() +
                                                             ": it has no field \"" + tok + "\""};
    }
  }
  return std::nullopt;
}

bool under(const std::string& e, const std::string& p) {
  return e == p || (e.size() > p.size() && e.compare(0, p.size(), p) == 0 && e[p.size()] == '/');
}

}  // namespace octosim::sweep
