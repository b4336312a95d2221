#pragma once
/// Helpers shared by the store tests: a temporary folder, a fake clock, deterministic rows.

#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "store/records.hpp"

// GCC 12 warns (-Wmissing-field-initializers) on C++20 designated initializers that leave
// members to their defaults, which is how these tests spell RunFinish{.status = ...}.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#endif

namespace octosim::store::testing {

/// A fresh folder under the system temp dir, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("octosim_store_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// A clock that ticks one second per call, from a fixed epoch.
struct FakeClock {
  std::shared_ptr<double> now = std::make_shared<double>(1.7e9);
  double operator()() const { return *now += 1.0; }
};

/// Deterministic rows: t = t0 + i·dt in column 0, then values mixing i, the column and `salt`.
inline TelemetryChunk make_chunk(std::size_t n_rows, int n_cols, double t0, double dt,
                                 std::uint64_t salt = 0) {
  TelemetryChunk c;
  c.n_cols = n_cols;
  for (std::size_t i = 0; i < n_rows; ++i) {
    c.data.push_back(t0 + static_cast<double>(i) * dt);
    for (int j = 1; j < n_cols; ++j)
      c.data.push_back(
          static_cast<double>((i + 1) * 1000003u + static_cast<std::size_t>(j) * 7919u + salt) / 3.0 - 1e5);
  }
  return c;
}

/// True when a and b hold the same doubles bit for bit.
inline bool bit_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

}  // namespace octosim::store::testing
