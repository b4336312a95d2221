#pragma once
/// Telemetry chunk blobs: doubles as little-endian IEEE-754 binary64, row-major. Bit-exact:
/// -0.0, denormals, infinities and NaN payloads come back as they went in.

#include <cstddef>
#include <span>
#include <vector>

namespace octosim::store {

std::vector<std::byte> encode_doubles(std::span<const double> values);
/// Throws StoreError when the blob's size is not a whole number of doubles.
std::vector<double> decode_doubles(std::span<const std::byte> blob);
/// Appends the decoded doubles of `blob` to `out`.
void decode_doubles_into(std::span<const std::byte> blob, std::vector<double>& out);

}  // namespace octosim::store
