#include "fuzz/scratch_tree.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>

namespace fs = std::filesystem;

namespace cogrec::fuzz {
namespace {

fs::path* g_root = nullptr;

void RemoveRoot() {
  std::error_code ignored;
  if (g_root != nullptr) fs::remove_all(*g_root, ignored);
}

}  // namespace

ScratchTree& ScratchTree::Get() {
  static ScratchTree tree;
  return tree;
}

ScratchTree::ScratchTree() {
  std::string pattern = (fs::temp_directory_path() / "cogrec-fuzz-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) {
    std::perror("cogrec fuzz: mkdtemp");
    std::abort();
  }
  root_ = pattern;
  input_ = root_ / "input";
  fs::create_directory(input_);
  for (const char* dir : {"models", "worlds", "scenarios"}) {
    fs::create_directory_symlink(fs::path(COGREC_SOURCE_DIR) / dir, root_ / dir);
  }
  g_root = new fs::path(root_);
  std::atexit(RemoveRoot);
}

fs::path ScratchTree::Write(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const fs::path path = input_ / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::perror(("cogrec fuzz: cannot write " + path.string()).c_str());
    std::abort();
  }
  return path;
}

const fs::path& ScratchTree::FreshInputDir() {
  fs::remove_all(input_);
  fs::create_directory(input_);
  return input_;
}

}  // namespace cogrec::fuzz
