#pragma once
// File helpers the test programs share: a whole file as a string, and an empty folder of one's own.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace test_files {

// The file's bytes ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// base/esplab_<tag>_<pid>, emptied and created: a folder no other test process shares.
inline std::filesystem::path freshDir(const std::filesystem::path& base, const std::string& tag) {
  const std::filesystem::path d = base / ("esplab_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace test_files
