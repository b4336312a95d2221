#include "store/server_keys.hpp"

#include <cstring>

namespace octosim::store {

std::string server_key(Database& db, std::string_view name, const std::function<std::string()>& generate,
                       double now) {
  Transaction tx(db);
  {
    Statement s = db.prepare("SELECT key FROM server_keys WHERE name = ?1");
    s.bind(1, name);
    if (s.step()) {
      const auto blob = s.column_blob(0);
      std::string key(blob.size(), '\0');
      if (!blob.empty()) std::memcpy(key.data(), blob.data(), blob.size());
      return key;  // nothing written: the transaction rolls back harmlessly
    }
  }
  const std::string key = generate();
  Statement ins = db.prepare("INSERT INTO server_keys (name, key, created_at) VALUES (?1, ?2, ?3)");
  ins.bind(1, name)
      .bind(2, std::span<const std::byte>(reinterpret_cast<const std::byte*>(key.data()), key.size()))
      .bind(3, now)
      .run();
  tx.commit();
  return key;
}

}  // namespace octosim::store
