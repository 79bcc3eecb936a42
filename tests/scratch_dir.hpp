#pragma once
// A test's scratch folder under $TEST_TMPDIR (the build tree's test-tmp/, set by
// tests/CMakeLists.txt), else /tmp.
#include <cstdlib>
#include <filesystem>
#include <string>

namespace pptrack::test {

/// The folder NAME under the scratch root, emptied and made.
inline std::string ScratchDir(const std::string& name) {
  const char* env = std::getenv("TEST_TMPDIR");
  const std::filesystem::path dir = std::filesystem::path(env && *env ? env : "/tmp") / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace pptrack::test
