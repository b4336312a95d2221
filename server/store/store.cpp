#include "store/store.hpp"

namespace octosim::store {

Store::Store(const std::filesystem::path& path, StoreOptions options) : path_(path) {
  if (options.migrations_dir.empty()) options.migrations_dir = find_migrations_dir();
  Database db = Database::open(path, options.migrations_dir, options.open);
  {
    RunRepository repo(db, options.writer.clock ? options.writer.clock : Clock(unix_now));
    interrupted_at_open_ = repo.mark_unfinished_interrupted();
    if (options.writer.retention.enabled()) repo.enforce_retention(options.writer.retention);
  }
  writer_ = std::make_unique<StoreWriter>(std::move(db), std::move(options.writer));
  readers_ = std::make_unique<ReaderPool>(path, options.readers, options.open);
}

Store::~Store() {
  readers_.reset();
  if (writer_) writer_->close();
}

}  // namespace octosim::store
