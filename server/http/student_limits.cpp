#include "http/student_limits.hpp"

#include <algorithm>
#include <cmath>

namespace octosim::http {

namespace {
constexpr auto kWindow = std::chrono::seconds(60);
}

StudentLimits::StudentLimits(int max_live, int per_minute)
    : max_live_(std::max(0, max_live)), per_minute_(std::max(0, per_minute)) {}

StudentLimits::Decision StudentLimits::reserve(const std::string& student,
                                               const std::function<bool(const std::string&)>& is_live,
                                               Clock::time_point now) {
  std::lock_guard lock(mu_);
  Student& s = students_[student];
  std::erase_if(s.live, [&](const std::string& id) { return !is_live(id); });
  while (!s.at.empty() && now - s.at.front() >= kWindow) s.at.pop_front();
  Decision d;
  const int live = static_cast<int>(s.live.size()) + s.pending;
  if (max_live_ > 0 && live >= max_live_) {
    d.allowed = false;
    d.retry_after_s = kLiveRetryAfterS;
    d.detail = "you have " + std::to_string(live) + " runs live at once, the limit (" +
               std::to_string(max_live_) + " per student); one must end first: cancel one or let it finish";
  } else if (per_minute_ > 0 && static_cast<int>(s.at.size()) >= per_minute_) {
    const double wait = std::chrono::duration<double>(s.at.front() + kWindow - now).count();
    d.allowed = false;
    d.retry_after_s = std::max(1, static_cast<int>(std::ceil(wait)));
    d.detail = "you created " + std::to_string(s.at.size()) + " runs in the last minute, the limit (" +
               std::to_string(per_minute_) + " runs per minute per student); retry in " +
               std::to_string(d.retry_after_s) + " s";
  }
  if (!d.allowed) {
    if (s.live.empty() && s.pending == 0 && s.at.empty()) students_.erase(student);
    return d;
  }
  ++s.pending;
  s.at.push_back(now);
  return d;
}

void StudentLimits::created(const std::string& student, const std::string& run_id) {
  std::lock_guard lock(mu_);
  auto it = students_.find(student);
  if (it == students_.end()) return;
  it->second.pending = std::max(0, it->second.pending - 1);
  it->second.live.push_back(run_id);
}

void StudentLimits::not_created(const std::string& student) {
  std::lock_guard lock(mu_);
  auto it = students_.find(student);
  if (it == students_.end()) return;
  Student& s = it->second;
  s.pending = std::max(0, s.pending - 1);
  if (!s.at.empty()) s.at.pop_back();  // a refused creation does not count against the minute
  if (s.live.empty() && s.pending == 0 && s.at.empty()) students_.erase(it);
}

}  // namespace octosim::http
