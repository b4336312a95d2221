#pragma once
/// Run creation rate per client address: a token bucket (burst B, refilled at R tokens/s).
/// R = 0 turns the limit off. Thread-safe; the table of clients is bounded (the least
/// recently seen are forgotten first, which only ever gives a client a full bucket back).

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>
#include <unordered_map>

namespace octosim::http {

class RateLimiter {
 public:
  using Clock = std::chrono::steady_clock;

  RateLimiter(double rate_per_s, double burst, std::size_t max_clients = 10000);

  struct Decision {
    bool allowed = true;
    int retry_after_s = 0;  // when refused: whole seconds until a token is back (>= 1)
  };
  /// Takes one token of `client`'s bucket if there is one.
  Decision take(const std::string& client, Clock::time_point now = Clock::now());

  bool enabled() const { return rate_ > 0; }

 private:
  struct Bucket {
    double tokens;
    Clock::time_point last;
  };
  double rate_, burst_;
  std::size_t max_clients_;
  std::mutex mutex_;
  std::unordered_map<std::string, Bucket> buckets_;
};

}  // namespace octosim::http
