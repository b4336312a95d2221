#include "store/run_id.hpp"

#include <chrono>
#include <mutex>
#include <random>

namespace octosim::store {

namespace {
constexpr char kAlphabet[] = "0123456789abcdefghjkmnpqrstvwxyz";  // Crockford base32, lowercase
constexpr std::uint32_t kRandomMax = (1u << 30) - 1;
}  // namespace

std::string make_run_id(std::uint64_t unix_ms, std::uint32_t random30) {
  std::string id(kRunIdLength, '0');
  for (int i = 9; i >= 0; --i, unix_ms >>= 5) id[static_cast<std::size_t>(i)] = kAlphabet[unix_ms & 31];
  for (int i = 15; i >= 10; --i, random30 >>= 5) id[static_cast<std::size_t>(i)] = kAlphabet[random30 & 31];
  return id;
}

std::string new_run_id() {
  static std::mutex mutex;
  static std::mt19937 rng{std::random_device{}()};
  static std::uint64_t last_ms = 0;
  static std::uint32_t last_random = 0;
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  std::uint64_t ms =
      static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::milliseconds>(now).count());
  std::lock_guard lock(mutex);
  std::uint32_t random = 0;
  if (ms <= last_ms) {  // same millisecond (or the clock went back): keep increasing
    ms = last_ms;
    random = last_random + 1;
    if (random > kRandomMax) {
      ++ms;
      random = rng() & (kRandomMax >> 1);
    }
  } else {
    random = rng() & (kRandomMax >> 1);  // leave room to count up within the millisecond
  }
  last_ms = ms;
  last_random = random;
  return make_run_id(ms, random);
}

bool is_valid_run_id(std::string_view id) {
  if (id.size() != kRunIdLength) return false;
  for (char c : id)
    if (std::string_view(kAlphabet).find(c) == std::string_view::npos) return false;
  return true;
}

}  // namespace octosim::store
