#include "store/telemetry_codec.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "store/database.hpp"

namespace octosim::store {

namespace {
std::uint64_t swap_bytes(std::uint64_t v) {  // std::byteswap is C++23
  std::uint64_t r = 0;
  for (int i = 0; i < 8; ++i, v >>= 8) r = (r << 8) | (v & 0xff);
  return r;
}
}  // namespace

static_assert(sizeof(double) == 8 && std::numeric_limits<double>::is_iec559, "IEEE-754 doubles required");

std::vector<std::byte> encode_doubles(std::span<const double> values) {
  std::vector<std::byte> out(values.size() * sizeof(double));
  if constexpr (std::endian::native == std::endian::little) {
    if (!values.empty()) std::memcpy(out.data(), values.data(), out.size());
  } else {
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::uint64_t bits = swap_bytes(std::bit_cast<std::uint64_t>(values[i]));
      std::memcpy(out.data() + i * 8, &bits, 8);
    }
  }
  return out;
}

void decode_doubles_into(std::span<const std::byte> blob, std::vector<double>& out) {
  if (blob.size() % sizeof(double) != 0)
    throw StoreError(-1, "corrupt telemetry chunk: " + std::to_string(blob.size()) + " bytes");
  const std::size_t n = blob.size() / sizeof(double);
  const std::size_t at = out.size();
  out.resize(at + n);
  if (n == 0) return;
  std::memcpy(out.data() + at, blob.data(), blob.size());
  if constexpr (std::endian::native != std::endian::little) {
    for (std::size_t i = at; i < out.size(); ++i)
      out[i] = std::bit_cast<double>(swap_bytes(std::bit_cast<std::uint64_t>(out[i])));
  }
}

std::vector<double> decode_doubles(std::span<const std::byte> blob) {
  std::vector<double> out;
  decode_doubles_into(blob, out);
  return out;
}

}  // namespace octosim::store
