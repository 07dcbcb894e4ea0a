#pragma once

// Runs the built `cogrec` binary for the CLI tests, from the source root.

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

namespace cogrec::testing {

struct RunResult {
  int status = -1;  // exit status; -1 when the process did not exit normally
  std::string stdout_text;
  std::string stderr_text;
};

// `args` go to the shell as written (quote paths with spaces). COGREC_SOURCE_DIR and
// COGREC_BIN_DIR come from cogrec_add_test.
inline RunResult RunCogrec(const std::string& args) {
  static int call = 0;
  const std::filesystem::path err =
      std::filesystem::temp_directory_path() /
      ("cogrec_cli_err_" + std::to_string(::getpid()) + "_" + std::to_string(++call));
  const std::string command = std::string("cd ") + COGREC_SOURCE_DIR + " && " + COGREC_BIN_DIR +
                              "/cogrec " + args + " 2> " + err.string();
  RunResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) result.stdout_text.append(buffer, n);
  const int status = ::pclose(pipe);
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  result.stderr_text.assign(std::istreambuf_iterator<char>(in), {});
  std::filesystem::remove(err);
  return result;
}

// A fresh, empty directory for the running test, TMP/PREFIX_PID_TEST (the caller removes it; a
// parameterized test's "/" in its name becomes "_").
inline std::filesystem::path FreshTestDir(const std::string& prefix) {
  std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::replace(test.begin(), test.end(), '/', '_');
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      (prefix + "_" + std::to_string(::getpid()) + "_" + test);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace cogrec::testing
