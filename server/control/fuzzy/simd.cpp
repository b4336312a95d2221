#include "control/fuzzy/simd.hpp"

#include <cstdlib>
#include <cstring>

namespace octosim::control::simd {

bool has_avx2() {
#if defined(__x86_64__)
  static const bool yes = [] {
    // OCTOSIM_SIMD=portable keeps the 128-bit path on any CPU, so that anyone can check that a
    // run's numbers do not depend on the width (tests/cli/simd_widths_test.sh does).
    const char* choice = std::getenv("OCTOSIM_SIMD");
    if (choice && std::strcmp(choice, "portable") == 0) return false;
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return yes;
#else
  return false;
#endif
}

std::optional<std::string> width_choice_error(const char* value) {
  if (!value || *value == '\0' || std::strcmp(value, "best") == 0 || std::strcmp(value, "portable") == 0)
    return std::nullopt;
  return std::string("OCTOSIM_SIMD: must be best or portable (or unset), got \"") + value + "\"";
}

std::optional<std::string> environment_error() {
  return width_choice_error(std::getenv("OCTOSIM_SIMD"));
}

}  // namespace octosim::control::simd
