// JSON text from outside (request bodies, WebSocket messages, config files, --set values) becomes
// a document here and nowhere else, so every such input gets the same limits and the same errors.
#include <nlohmann/json.hpp>
#include <string>
#include <unordered_set>
#include <vector>

#include "config/run_config_json.hpp"

namespace octosim::config {

using nlohmann::json;

namespace {

struct TooDeep {};
struct DuplicateKey {
  std::string pointer;
};

// Where the parser is: one frame per open object (its keys so far, the one being read) or array
// (how many elements are complete), so a duplicate key can be named by its JSON Pointer.
class OpenContainers {
 public:
  void open(bool is_object) { frames_.push_back(Frame{is_object, {}, {}, 0}); }
  void close() {
    frames_.pop_back();
    element_done();
  }
  void element_done() {
    if (!frames_.empty() && !frames_.back().is_object) ++frames_.back().count;
  }
  void key(const std::string& k) {
    Frame& top = frames_.back();
    if (!top.keys.insert(k).second) throw DuplicateKey{pointer_to_top() + "/" + escape_pointer_token(k)};
    top.key = k;
  }

 private:
  struct Frame {
    bool is_object;
    std::unordered_set<std::string> keys;
    std::string key;
    std::size_t count;
  };
  std::string pointer_to_top() const {
    std::string p;
    for (std::size_t i = 0; i + 1 < frames_.size(); ++i)
      p += "/" +
           (frames_[i].is_object ? escape_pointer_token(frames_[i].key) : std::to_string(frames_[i].count));
    return p;
  }
  std::vector<Frame> frames_;
};

}  // namespace

std::optional<FieldError> parse_json_text(std::string_view text, int max_depth, json& out) {
  // Said as such, not as a syntax error at byte 1: an empty body or file is a payload lost on the
  // way more often than a wish for every default, which {} says.
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos)
    return FieldError{"", "the JSON text is empty: send a JSON object ({} takes every default)"};
  OpenContainers open;
  try {
    // The callback sees every value's depth while parsing, so a deep document is refused
    // before it is built (nothing recursive ever walks it), and every key as it comes, so a
    // repeated one is refused rather than silently replacing the first.
    out = json::parse(text.begin(), text.end(),
                      [max_depth, &open](int depth, json::parse_event_t ev, json& parsed) {
                        if (depth > max_depth) throw TooDeep{};
                        switch (ev) {
                          case json::parse_event_t::object_start:
                            open.open(true);
                            break;
                          case json::parse_event_t::array_start:
                            open.open(false);
                            break;
                          case json::parse_event_t::key:
                            open.key(parsed.get_ref<const std::string&>());
                            break;
                          case json::parse_event_t::object_end:
                          case json::parse_event_t::array_end:
                            open.close();
                            break;
                          case json::parse_event_t::value:
                            open.element_done();
                            break;
                        }
                        return true;
                      });
  } catch (const TooDeep&) {
    return FieldError{"", "JSON nesting deeper than " + std::to_string(max_depth)};
  } catch (const DuplicateKey& d) {
    return FieldError{d.pointer, "duplicate key"};
  } catch (const json::parse_error& e) {
    return FieldError{"", "invalid JSON at byte " + std::to_string(e.byte)};
  } catch (const json::exception&) {  // e.g. out_of_range for 1e400
    return FieldError{"", "invalid JSON: a number is out of range"};
  }
  return std::nullopt;
}

}  // namespace octosim::config
