// The server's keys: made once, read back at every start, each database its own.
#include "store/server_keys.hpp"

#include <gtest/gtest.h>

#include "store_test_util.hpp"

namespace octosim::store {
namespace {

TEST(ServerKeys, MadeOnceThenReadBackAfterAReopen) {
  testing::TempDir dir;
  int made = 0;
  auto generate = [&] {
    ++made;
    return std::string("\x00\x01key-bytes-\xff\x7f-of-32-bytes-long", 32);
  };
  std::string first;
  {
    Database db = Database::open(dir.path() / "a.db", source_migrations_dir());
    first = server_key(db, "student-cookie", generate, 1.0);
    EXPECT_EQ(server_key(db, "student-cookie", generate, 2.0), first);
  }
  EXPECT_EQ(made, 1);
  EXPECT_EQ(first.size(), 32u);
  EXPECT_EQ(first[0], '\0');  // bytes, not text: a zero byte survives
  Database again = Database::open(dir.path() / "a.db", source_migrations_dir());
  EXPECT_EQ(server_key(again, "student-cookie", generate, 3.0), first);
  EXPECT_EQ(made, 1);
  // Another name, another key.
  EXPECT_EQ(server_key(
                again, "other", [] { return std::string(16, 'o'); }, 3.0),
            std::string(16, 'o'));
}

TEST(ServerKeys, AnotherDatabaseHasItsOwn) {
  testing::TempDir dir;
  Database a = Database::open(dir.path() / "a.db", source_migrations_dir());
  Database b = Database::open(dir.path() / "b.db", source_migrations_dir());
  EXPECT_EQ(server_key(
                a, "k", [] { return std::string(32, 'a'); }, 1.0),
            std::string(32, 'a'));
  EXPECT_EQ(server_key(
                b, "k", [] { return std::string(32, 'b'); }, 1.0),
            std::string(32, 'b'));
}

TEST(ServerKeys, AKeyTooShortIsRefusedByTheSchema) {
  testing::TempDir dir;
  Database db = Database::open(dir.path() / "a.db", source_migrations_dir());
  EXPECT_THROW(server_key(
                   db, "k", [] { return std::string(4, 'a'); }, 1.0),
               StoreError);
}

}  // namespace
}  // namespace octosim::store
