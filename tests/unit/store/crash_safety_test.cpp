// A writer process killed (SIGKILL) in the middle of writing leaves a sound database in which
// every completed run is whole.

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <set>
#include <thread>

#include "store/run_id.hpp"
#include "store/store.hpp"
#include "store_test_util.hpp"

namespace octosim::store {
namespace {

using nlohmann::json;
using testing::bit_equal;
using testing::make_chunk;
using testing::TempDir;

constexpr int kCols = 20;
constexpr std::size_t kChunkRows = 400;
constexpr int kChunks = 3;

// The rows of completed run number i, regenerated to check what survived.
std::vector<double> rows_of(int i) {
  std::vector<double> all;
  for (int c = 0; c <= kChunks; ++c) {  // kChunks appended chunks, then the final one
    const TelemetryChunk ch = make_chunk(kChunkRows, kCols, c * static_cast<double>(kChunkRows), 1.0,
                                         static_cast<std::uint64_t>(i));
    all.insert(all.end(), ch.data.begin(), ch.data.end());
  }
  return all;
}

// The child: completes runs one after another while a long run keeps streaming telemetry, and
// reports each completed run's name on `fd` once flush() says it is committed. Never returns.
[[noreturn]] void write_until_killed(const std::filesystem::path& path, int fd) {
  try {
    StoreOptions options;
    options.writer.log = [](const std::string&) {};
    Store store(path, options);
    RunRecord live;
    live.id = new_run_id();
    live.name = "live";
    live.status = RunStatus::running;
    store.writer().create_run(live);
    double live_t = 0.0;
    for (int i = 0;; ++i) {
      RunRecord r;
      r.id = new_run_id();
      r.name = "crash-" + std::to_string(i);
      r.status = RunStatus::running;
      store.writer().create_run(r);
      for (int c = 0; c < kChunks; ++c) {
        store.writer().append_telemetry(
            r.id, make_chunk(kChunkRows, kCols, c * static_cast<double>(kChunkRows), 1.0,
                             static_cast<std::uint64_t>(i)));
        store.writer().append_telemetry(live.id, make_chunk(kChunkRows, kCols, live_t, 1e-3));
        live_t += 1.0;
      }
      RunFinish f;
      f.status = RunStatus::completed;
      f.metrics = json{{"steps", (kChunks + 1) * kChunkRows}, {"i", i}};
      f.final_chunk = make_chunk(kChunkRows, kCols, kChunks * static_cast<double>(kChunkRows), 1.0,
                                 static_cast<std::uint64_t>(i));
      store.writer().finish_run(r.id, std::move(f));
      store.writer().flush();
      const std::string line = r.name + "\n";
      if (::write(fd, line.data(), line.size()) < 0) break;
    }
  } catch (...) {
  }
  ::_exit(1);
}

std::set<std::string> read_names(int fd, std::string& pending) {
  std::set<std::string> names;
  char buf[4096];
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) break;
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    pending.append(buf, static_cast<std::size_t>(n));
  }
  for (std::size_t at; (at = pending.find('\n')) != std::string::npos; pending.erase(0, at + 1))
    names.insert(pending.substr(0, at));
  return names;
}

TEST(CrashSafetyTest, SigkillMidWriteLeavesCompletedRunsWhole) {
  TempDir dir;
  const auto path = dir / "data/octosim.db";
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(fds[0]);
    write_until_killed(path, fds[1]);
  }
  ::close(fds[1]);

  // Let it complete a few runs, then kill it wherever it is (most likely inside a write).
  std::set<std::string> reported;
  std::string pending;
  const auto start = std::chrono::steady_clock::now();
  while (reported.size() < 4 && std::chrono::steady_clock::now() - start < std::chrono::seconds(10)) {
    pollfd p{fds[0], POLLIN, 0};
    ::poll(&p, 1, 20);
    for (const auto& n : read_names(fds[0], pending)) reported.insert(n);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(37));  // off the run boundaries
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int wstatus = 0;
  ASSERT_EQ(::waitpid(pid, &wstatus, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(wstatus)) << "the child ended by itself";
  for (const auto& n : read_names(fds[0], pending)) reported.insert(n);
  ::close(fds[0]);
  ASSERT_GE(reported.size(), 4u);

  {
    Database db = Database::open(path, source_migrations_dir());
    EXPECT_EQ(db.integrity_check(), "ok");
    EXPECT_EQ(db.query_int("PRAGMA foreign_key_check"), std::nullopt);  // no orphan rows
  }
  Store store(path);
  EXPECT_GE(store.interrupted_at_open(), 1);  // at least the live run
  store.readers().with([&](RunRepository& repo) {
    std::set<std::string> completed;
    for (ListQuery q{.limit = 1000};;) {
      const ListPage page = repo.list_runs(q);
      for (const RunRecord& r : page.runs) {
        EXPECT_TRUE(is_finished(r.status)) << r.name;
        if (r.status != RunStatus::completed) continue;
        completed.insert(r.name);
        // Every completed run is whole, reported or not (the one that committed as it died).
        const int i = std::stoi(r.name.substr(6));
        ASSERT_TRUE(r.metrics) << r.name;
        EXPECT_EQ(r.metrics->at("i"), i);
        EXPECT_TRUE(bit_equal(repo.read_telemetry(r.id).data, rows_of(i))) << r.name;
      }
      if (!page.next_cursor) break;
      q.cursor = *page.next_cursor;
    }
    for (const auto& name : reported) EXPECT_TRUE(completed.count(name)) << name << " was lost";
  });
}

}  // namespace
}  // namespace octosim::store
