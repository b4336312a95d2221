#pragma once
/// The server's secrets kept in its database (server_keys, db/003_owners.sql): each made once
/// and read back at every start, so what they sign outlives a restart. The store does not make
/// them (it knows no cryptography): the caller hands it a generator.

#include <functional>
#include <string>
#include <string_view>

#include "store/database.hpp"

namespace octosim::store {

/// The key named `name`: the stored one, else `generate()`'s, stored first (once, in a
/// transaction: two processes starting at once end with the same key). Throws StoreError.
std::string server_key(Database& db, std::string_view name, const std::function<std::string()>& generate,
                       double now);

}  // namespace octosim::store
