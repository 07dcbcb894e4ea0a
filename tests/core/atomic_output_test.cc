// Outputs appear whole or not at all.
#include "core/atomic_output.h"

#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace cogrec {
namespace {

namespace fs = std::filesystem;

class AtomicOutputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("atomic_output_test_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  // Nothing but the target itself is left in the folder.
  int EntriesIn(const fs::path& dir) const {
    return static_cast<int>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
  }
  fs::path root_;
};

TEST_F(AtomicOutputTest, DirectoryReplacesThePreviousOne) {
  const fs::path out = root_ / "out";
  fs::create_directories(out);
  std::ofstream(out / "old.txt") << "old";
  WriteAtomically(out, OutputKind::kDirectory,
                  [](const fs::path& staging) { std::ofstream(staging / "new.txt") << "new"; });
  EXPECT_TRUE(fs::exists(out / "new.txt"));
  EXPECT_FALSE(fs::exists(out / "old.txt"));
  EXPECT_EQ(EntriesIn(root_), 1);
}

TEST_F(AtomicOutputTest, FailureLeavesTheTargetAsItWasAndNoStaging) {
  const fs::path out = root_ / "models.json";
  std::ofstream(out) << "previous";
  EXPECT_THROW(WriteAtomically(out, OutputKind::kFile,
                               [](const fs::path& staging) {
                                 std::ofstream(staging) << "half";
                                 throw std::runtime_error("disk full");
                               }),
               std::runtime_error);
  std::ifstream in(out);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "previous");
  EXPECT_EQ(EntriesIn(root_), 1);
}

}  // namespace
}  // namespace cogrec
