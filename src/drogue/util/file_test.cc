#include "drogue/util/file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "drogue/util/error.h"

namespace drogue {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("drogue_file_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(CheckRegularFile, NamesAMissingFileADirectoryAndAFifo) {
  const fs::path dir = FreshDir("regular");
  std::ofstream(dir / "file") << "x";
  EXPECT_NO_THROW(CheckRegularFile((dir / "file").string(), "test file"));
  const auto message = [](const fs::path& path) {
    try {
      CheckRegularFile(path.string(), "test file");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(dir / "none"), (dir / "none").string() + ": no such test file");
  EXPECT_EQ(message(dir), dir.string() + ": not a regular file (test file expected)");
  ASSERT_EQ(mkfifo((dir / "fifo").c_str(), 0600), 0);
  EXPECT_EQ(message(dir / "fifo"), (dir / "fifo").string() + ": not a regular file (test file expected)");
  fs::remove_all(dir);
}

TEST(AtomicOutput, KeepsTheExtensionsAndAppearsOnlyOnCommit) {
  const fs::path dir = FreshDir("atomic");
  const fs::path path = dir / "calib.yaml.gz";
  {
    AtomicOutput output(path.string(), false);
    const std::string name = fs::path(output.temp_path()).filename().string();
    EXPECT_EQ(name.rfind("calib.tmp-", 0), 0u) << name;
    EXPECT_EQ(name.substr(name.size() - 8), ".yaml.gz") << name;
    std::ofstream(output.temp_path()) << "first";
  }
  EXPECT_TRUE(fs::is_empty(dir));  // not committed: nothing left
  {
    AtomicOutput output(path.string(), false);
    std::ofstream(output.temp_path()) << "second";
    output.Commit();
  }
  std::ifstream in(path);
  std::string text;
  in >> text;
  EXPECT_EQ(text, "second");
  fs::remove_all(dir);
}

TEST(AtomicOutput, WritesADeviceDirectly) {
  AtomicOutput output("/dev/null", false);
  EXPECT_EQ(output.temp_path(), "/dev/null");
  output.Commit();
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST(AtomicOutput, ReplacesADirectoryWholeAndRefusesToReplaceAFileByOne) {
  const fs::path dir = FreshDir("atomic_dir");
  fs::create_directories(dir / "out" / "stale");
  {
    AtomicOutput output((dir / "out").string(), true);
    std::ofstream(fs::path(output.temp_path()) / "new") << "x";
    output.Commit();
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "new"));
  EXPECT_FALSE(fs::exists(dir / "out" / "stale"));
  EXPECT_THROW(AtomicOutput((dir / "out" / "new").string(), true), InputError);
  EXPECT_THROW(AtomicOutput((dir / "out").string(), false), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace drogue
