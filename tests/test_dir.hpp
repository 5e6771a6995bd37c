// An empty folder for one test's files: build/test_output/<group>/<name>,
// emptied first so that a test never reads what an earlier run left.
#pragma once
#include <filesystem>
#include <string>

inline std::string fresh_test_dir(const char* group, const char* name) {
  const std::filesystem::path p = std::filesystem::path(BRECCIA_BINARY_DIR) / "test_output" / group / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}
