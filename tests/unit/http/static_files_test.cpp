#include "http/static_files.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace octosim::http {
namespace {

namespace fs = std::filesystem;

class StaticFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() / ("octosim_static_" + std::to_string(::getpid()));
    fs::remove_all(base_);
    fs::create_directories(base_ / "web" / "js");
    fs::create_directories(base_ / "outside");
    write(base_ / "web" / "index.html", "<!doctype html>");
    write(base_ / "web" / "js" / "main.js", "export {}");
    write(base_ / "web" / "data.bin", "x");
    write(base_ / "outside" / "secret.txt", "secret");
    fs::create_directory_symlink(base_ / "outside", base_ / "web" / "escape");
    fs::create_symlink(base_ / "web" / "js" / "main.js", base_ / "web" / "alias.js");
  }
  void TearDown() override { fs::remove_all(base_); }
  static void write(const fs::path& p, const char* text) { std::ofstream(p) << text; }
  Request get(std::string path) {
    Request r;
    r.method = "GET";
    r.target = path;
    split_target(r);
    return r;
  }
  fs::path base_;
};

TEST_F(StaticFilesTest, ServesFilesUnderTheRoot) {
  StaticFiles files(base_ / "web");
  ASSERT_TRUE(files.has_root());
  EXPECT_EQ(files.resolve("/js/main.js"), fs::canonical(base_ / "web" / "js" / "main.js"));
  EXPECT_EQ(files.resolve("/"), fs::canonical(base_ / "web" / "index.html"));
  EXPECT_EQ(files.resolve("/./js/./main.js"), fs::canonical(base_ / "web" / "js" / "main.js"));
  const Response r = files.serve(get("/js/main.js"));
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(r.body, "export {}");
}

TEST_F(StaticFilesTest, SymlinksInsideTheRootAreFine) {
  StaticFiles files(base_ / "web");
  EXPECT_TRUE(files.resolve("/alias.js"));
}

TEST_F(StaticFilesTest, RefusesEscapes) {
  StaticFiles files(base_ / "web");
  for (const char* p : {"/../outside/secret.txt", "/js/../../outside/secret.txt", "/escape/secret.txt", "/..",
                        "/js/..", "relative", "", "/js\\..\\..\\outside\\secret.txt"})
    EXPECT_FALSE(files.resolve(p)) << p;
  EXPECT_EQ(files.serve(get("/%2e%2e/outside/secret.txt")).status, 404);
  EXPECT_EQ(files.serve(get("/escape/secret.txt")).status, 404);
  EXPECT_EQ(files.serve(get("/%zz")).status, 400);
  EXPECT_EQ(files.serve(get("/index.html%00.js")).status, 400);
}

TEST_F(StaticFilesTest, OnlyAllowListedTypes) {
  StaticFiles files(base_ / "web");
  EXPECT_FALSE(files.resolve("/data.bin"));
  EXPECT_EQ(mime_type(".HTML"), "text/html; charset=utf-8");
  EXPECT_EQ(mime_type(".css"), "text/css; charset=utf-8");
  EXPECT_FALSE(mime_type(".exe"));
  EXPECT_FALSE(mime_type(""));
}

TEST_F(StaticFilesTest, PlaceholderWithoutARoot) {
  StaticFiles files(base_ / "missing");
  EXPECT_FALSE(files.has_root());
  const Response r = files.serve(get("/"));
  EXPECT_EQ(r.status, 200);
  EXPECT_NE(r.body.find("/api/health"), std::string::npos);
  EXPECT_EQ(files.serve(get("/js/main.js")).status, 404);
}

}  // namespace
}  // namespace octosim::http
