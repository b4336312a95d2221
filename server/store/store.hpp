#pragma once
/// The store as the server uses it: open (migrate, mark runs a previous process left unfinished
/// as interrupted, apply retention), one StoreWriter for writes, a ReaderPool for reads.
///
///   store::Store store("data/octosim.db", {.migrations_dir = "db"});   // or {} to look for db/
///   store.writer().finish_run(id, {...});                     // from the engine
///   auto run = store.readers().with([&](auto& r) { return r.get_run(id); });  // from HTTP

#include <cstdint>
#include <filesystem>
#include <memory>

#include "store/database.hpp"
#include "store/reader_pool.hpp"
#include "store/records.hpp"
#include "store/store_writer.hpp"

namespace octosim::store {

struct StoreOptions {
  std::filesystem::path migrations_dir;  // empty: find_migrations_dir()
  std::size_t readers = 4;               // read connections at most
  OpenOptions open;
  WriterOptions writer;  // writer.retention is also applied once at open
};

class Store {
 public:
  /// Throws StoreError when the database cannot be opened or migrated.
  explicit Store(const std::filesystem::path& path, StoreOptions options = {});
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;
  ~Store();  // drains the writer

  StoreWriter& writer() { return *writer_; }
  ReaderPool& readers() { return *readers_; }
  const std::filesystem::path& path() const { return path_; }
  /// Runs found queued or running at open, now interrupted.
  std::int64_t interrupted_at_open() const { return interrupted_at_open_; }

 private:
  std::filesystem::path path_;
  std::int64_t interrupted_at_open_ = 0;
  std::unique_ptr<StoreWriter> writer_;
  std::unique_ptr<ReaderPool> readers_;
};

}  // namespace octosim::store
