// hfx::AtomicFile: complete files or none, old files intact on failure, links followed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hfx/atomic_file.h"

namespace fs = std::filesystem;

namespace {

struct Dir {
  fs::path path;
  Dir() {
    std::string t = (fs::temp_directory_path() / "hfx_atomic_XXXXXX").string();
    path = mkdtemp(t.data());
  }
  ~Dir() { fs::remove_all(path); }
  int entries() const { return static_cast<int>(std::distance(fs::directory_iterator(path), {})); }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(AtomicFile, ReplacesOnlyOnCommit) {
  Dir d;
  const std::string target = (d.path / "a.txt").string();
  hfx::write_file_atomic(target, "old");
  {
    hfx::AtomicFile f(target);
    f.stream() << "new, never committed";
    EXPECT_EQ(d.entries(), 2);  // the target and the temporary file beside it
  }
  EXPECT_EQ(slurp(target), "old");
  EXPECT_EQ(d.entries(), 1);
  hfx::AtomicFile f(target);
  f.stream() << "new";
  f.commit();
  EXPECT_EQ(slurp(target), "new");
  EXPECT_EQ(d.entries(), 1);
}

TEST(AtomicFile, FollowsLinksAndRefusesFolders) {
  Dir d;
  fs::create_directory(d.path / "real");
  hfx::write_file_atomic((d.path / "real" / "x.txt").string(), "1");
  fs::create_symlink(d.path / "real" / "x.txt", d.path / "link.txt");
  hfx::write_file_atomic((d.path / "link.txt").string(), "2");
  EXPECT_TRUE(fs::is_symlink(d.path / "link.txt"));
  EXPECT_EQ(slurp(d.path / "real" / "x.txt"), "2");
  try {
    hfx::write_file_atomic((d.path / "real").string(), "3");
    ADD_FAILURE() << "a folder was replaced";
  } catch (const hfx::FileError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  try {
    hfx::write_file_atomic((d.path / "no" / "such.txt").string(), "4");
    ADD_FAILURE() << "wrote into a missing folder";
  } catch (const hfx::FileError& e) {
    EXPECT_NE(std::string(e.what()).find("no/such.txt"), std::string::npos) << e.what();
  }
}
