// io/result.hpp: write_file_atomic replaces a file whole, refuses to write over an input, and
// removes the temporaries that killed writers left behind (docs/RELIABILITY.md), but not a running
// writer's.
#include "rameno/io/result.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace atomic_write_test {

struct Scratch {
  fs::path path = fs::temp_directory_path() / ("rameno-atomic-write-" + std::to_string(::getpid()));
  Scratch() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Scratch() { fs::remove_all(path); }
};

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void touch(const fs::path& p) { std::ofstream(p) << "partial"; }

// A pid no process has: a child's that has exited and been reaped.
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

std::size_t temporaries_in(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().find(".tmp.") != std::string::npos;
  return n;
}

}  // namespace atomic_write_test

TEST(WriteFileAtomic, ReplacesTheFileAndLeavesNoTemporary) {
  atomic_write_test::Scratch s;
  const fs::path f = s.path / "out.csv";
  ASSERT_TRUE(rameno::io::write_file_atomic(f.string(), "first\n"));
  ASSERT_TRUE(rameno::io::write_file_atomic(f.string(), "second\n"));
  EXPECT_EQ(atomic_write_test::read(f), "second\n");
  EXPECT_EQ(atomic_write_test::temporaries_in(s.path), 0u);
}

TEST(WriteFileAtomic, RefusesToWriteOverAnInput) {
  atomic_write_test::Scratch s;
  const fs::path f = s.path / "in.tsv";
  atomic_write_test::touch(f);
  const auto r = rameno::io::write_file_atomic(f.string(), "x", {f.string()});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("refusing to overwrite"), std::string::npos);
  EXPECT_EQ(atomic_write_test::read(f), "partial");
}

TEST(WriteFileAtomic, RemovesTheTemporariesOfDeadWritersOnly) {
  atomic_write_test::Scratch s;
  const fs::path f = s.path / "angles.csv";
  const fs::path dead = s.path / (".angles.csv.tmp." + std::to_string(atomic_write_test::dead_pid()) + ".12345");
  // A running process's (this test's parent, alive as long as the test), another file's, and a
  // name that only looks like a temporary.
  const fs::path live = s.path / (".angles.csv.tmp." + std::to_string(::getppid()) + ".777");
  const fs::path other = s.path / (".summary.json.tmp." + std::to_string(atomic_write_test::dead_pid()) + ".1");
  const fs::path lookalike = s.path / ".angles.csv.tmp.notapid.1";
  for (const auto& p : {dead, live, other, lookalike}) atomic_write_test::touch(p);
  ASSERT_TRUE(rameno::io::write_file_atomic(f.string(), "a,b\n"));
  EXPECT_EQ(atomic_write_test::read(f), "a,b\n");
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_TRUE(fs::exists(lookalike));
}
