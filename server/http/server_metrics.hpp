#pragma once
/// Counters of the HTTP layer for GET /metrics: requests by status code, WebSocket clients,
/// frames dropped for slow viewers. Lock-free where it is hot.

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

namespace octosim::http {

class ServerMetrics {
 public:
  void count_request(int status) {
    if (status >= 100 && status < 600)
      by_code_[static_cast<std::size_t>(status)].fetch_add(1, std::memory_order_relaxed);
  }
  void ws_opened() {
    ws_clients_.fetch_add(1, std::memory_order_relaxed);
    ws_total_.fetch_add(1, std::memory_order_relaxed);
  }
  void ws_closed() { ws_clients_.fetch_sub(1, std::memory_order_relaxed); }
  void frames_dropped(std::uint64_t n) { dropped_.fetch_add(n, std::memory_order_relaxed); }
  void message_sent() { sent_.fetch_add(1, std::memory_order_relaxed); }

  std::int64_t ws_clients() const { return ws_clients_.load(std::memory_order_relaxed); }
  std::uint64_t ws_total() const { return ws_total_.load(std::memory_order_relaxed); }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  std::uint64_t sent() const { return sent_.load(std::memory_order_relaxed); }
  std::uint64_t requests(int status) const {
    return by_code_[static_cast<std::size_t>(status)].load(std::memory_order_relaxed);
  }

  /// Appends the Prometheus text of these counters.
  void append_prometheus(std::string& out) const;

 private:
  std::array<std::atomic<std::uint64_t>, 600> by_code_{};
  std::atomic<std::int64_t> ws_clients_{0};
  std::atomic<std::uint64_t> ws_total_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> sent_{0};
};

}  // namespace octosim::http
