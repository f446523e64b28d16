#pragma once
// Helpers shared by the tracks tests: a cache of built-in tracks (building the race track takes
// a few tenths of a second, so each is built once per test program) and temp files.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "tracks/track_loader.h"

namespace tracks::test {

inline const Track& builtIn(const std::string& name) {
  static std::map<std::string, Track> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, loadTrack(name)).first;
  return it->second;
}

// Writes `text` to a fresh file in the temp directory and returns its path.
inline std::string writeTemp(const std::string& file_name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "esplab_tracks_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / file_name).string();
  std::ofstream(path) << text;
  return path;
}

}  // namespace tracks::test
