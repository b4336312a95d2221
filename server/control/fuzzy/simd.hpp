#pragma once
/// Four doubles at a time for the fuzzy kernels (rule_passes), written once with GCC
/// vector extensions and compiled twice: with 256-bit vectors inside functions built for AVX2,
/// with 128-bit pairs elsewhere. A kernel keeps lane i on the same data at either width and
/// combines lanes in one fixed order, so both widths give the same bits.

#include <cstring>
#include <optional>
#include <string>

#pragma GCC diagnostic push
// These vectors never cross a call that is not inlined, so the ABI GCC warns about (how a
// 256-bit vector is passed without AVX) is never used.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace octosim::control::simd {

/// Which implementation a kernel uses: `best` is AVX2 where the CPU has it; tests run both.
enum class Width { best, portable };

/// The CPU has AVX2 (x86-64 only; false elsewhere), and the environment does not ask for the
/// portable path (OCTOSIM_SIMD=portable).
bool has_avx2();

/// Why `value`, read from OCTOSIM_SIMD, is not a width this build knows (unset or empty,
/// `best`, `portable`): the message names the variable and the values allowed. The kernels
/// cannot fail mid-flight, so they read an unknown value as `best`; the program that reads the
/// environment asks this first and refuses to fly (this layer neither prints nor exits).
std::optional<std::string> width_choice_error(const char* value);
/// width_choice_error of the process's OCTOSIM_SIMD.
std::optional<std::string> environment_error();

using D2 = double __attribute__((vector_size(16)));
using D4 = double __attribute__((vector_size(32)));
/// The integer vector of V's size, as V's comparisons give it: lane masks and bit patterns.
template <class V>
using Int = decltype(V{} < V{});

template <class V>
inline constexpr int kLanes = sizeof(V) / sizeof(double);
inline constexpr int kGroup = 4;  // doubles per step of a kernel: one D4 or two D2

template <class V>
[[gnu::always_inline]] inline V load(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <class V>
[[gnu::always_inline]] inline void store(double* p, const V& v) {
  std::memcpy(p, &v, sizeof v);
}

template <class V>
[[gnu::always_inline]] inline V splat(double x) {
  return V{} + x;
}

}  // namespace octosim::control::simd

#pragma GCC diagnostic pop
