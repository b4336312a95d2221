#pragma once
/// A lab class's limits per student (serve --students): runs live (queued or flying) at once,
/// and runs created per minute (a sliding window of 60 s). A creation reserves its place before
/// the run exists (so two POSTs at once cannot both take the last one) and is confirmed or given
/// back when the service answers. Which earlier runs are still live is the engine's to say (the
/// caller's `is_live`), so a run that ends frees its place at once, whoever ended it.
/// Thread-safe; a student with nothing live and nothing in the last minute is forgotten.

#include <chrono>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

namespace octosim::http {

class StudentLimits {
 public:
  using Clock = std::chrono::steady_clock;

  /// 0 for either: that limit is off.
  StudentLimits(int max_live, int per_minute);

  struct Decision {
    bool allowed = true;
    int retry_after_s = 0;  // when refused: whole seconds, >= 1
    std::string detail;     // when refused: which limit, and when to retry
  };
  /// Reserves a run for `student` unless one of the limits is reached.
  Decision reserve(const std::string& student, const std::function<bool(const std::string&)>& is_live,
                   Clock::time_point now = Clock::now());
  /// The reserved run was created (`run_id`), or was not (its place goes back).
  void created(const std::string& student, const std::string& run_id);
  void not_created(const std::string& student);

  /// Seconds a student at the live limit is told to wait: runs end when they end.
  static constexpr int kLiveRetryAfterS = 5;

 private:
  struct Student {
    std::vector<std::string> live;     // runs created, live when last looked
    int pending = 0;                   // reserved, not yet answered
    std::deque<Clock::time_point> at;  // creations in the last minute, oldest first
  };
  int max_live_, per_minute_;
  std::mutex mu_;
  std::unordered_map<std::string, Student> students_;
};

}  // namespace octosim::http
