#pragma once
// --script-keys FILE: key presses for tests and benchmarks, one per line "TIME_S KEY down|up"
// (TIME_S: wall-clock seconds since the loop started; KEY: a name from the key table, e.g. "up",
// "esc"; '#' starts a comment). They are fed through the same key handler as GLFW's key events,
// at the first frame at or after their time, as a person's keys arrive with the frame's events.
#include <string>
#include <string_view>
#include <vector>

namespace game::play {

struct ScriptedKey {
  double time_s = 0;  // wall time since the loop started [s]
  int key = 0;        // GLFW key code
  bool down = true;
};

// Throws esplab::LoadError naming the file, "line N" and what is wrong (an unknown key lists the
// key names). Events come out sorted by time, file order kept for equal times.
std::vector<ScriptedKey> parseScriptKeys(std::string_view text, const std::string& file);
std::vector<ScriptedKey> readScriptKeys(const std::string& path);

}  // namespace game::play
