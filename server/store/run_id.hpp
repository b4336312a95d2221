#pragma once
/// Run ids: 16 characters of lowercase Crockford base32, 10 for the creation time in
/// milliseconds then 6 random (30 bits). Ids sort as their creation times do, so "newest first"
/// is ORDER BY id DESC; within one process they are strictly increasing even within a
/// millisecond (the random part is incremented, as ULID's monotonic mode does).

#include <cstdint>
#include <string>
#include <string_view>

namespace octosim::store {

inline constexpr std::size_t kRunIdLength = 16;

/// A new id; thread-safe.
std::string new_run_id();
/// The id for time `unix_ms` with random part `random30` (tests, and new_run_id).
std::string make_run_id(std::uint64_t unix_ms, std::uint32_t random30);
/// True for a string new_run_id could have made (use to reject junk ids at the edge).
bool is_valid_run_id(std::string_view id);

}  // namespace octosim::store
