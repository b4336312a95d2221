#include "core/run_status.hpp"

namespace octosim {

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::queued:
      return "queued";
    case RunStatus::running:
      return "running";
    case RunStatus::completed:
      return "completed";
    case RunStatus::diverged:
      return "diverged";
    case RunStatus::grounded:
      return "grounded";
    case RunStatus::cancelled:
      return "cancelled";
    case RunStatus::failed:
      return "failed";
    case RunStatus::interrupted:
      return "interrupted";
  }
  return "failed";
}

std::optional<RunStatus> parse_run_status(std::string_view name) {
  for (RunStatus s : kAllRunStatuses)
    if (name == to_string(s)) return s;
  return std::nullopt;
}

}  // namespace octosim
