#include "game/play/keys.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdio>

namespace game::play {

namespace {

using input::Action;

std::string_view actionSummary(Action a) {
  for (const input::ActionInfo& info : input::actionList())
    if (info.action == a) return info.summary;
  return "";
}

KeyBinding actionKey(int key, std::string_view name, std::string_view label, Action a) {
  return {key, name, label, KeyRole::Action, a, Control::Count, actionSummary(a)};
}
KeyBinding controlKey(int key, std::string_view name, std::string_view label, Control c,
                      std::string_view summary) {
  return {key, name, label, KeyRole::Control, Action::Count, c, summary};
}

}  // namespace

const std::vector<KeyBinding>& keyTable() {
  static const std::vector<KeyBinding> table = {
      controlKey(GLFW_KEY_UP, "up", "Up", Control::Throttle, "throttle (ramps up while held)"),
      controlKey(GLFW_KEY_DOWN, "down", "Down", Control::Brake, "brake (ramps up while held)"),
      controlKey(GLFW_KEY_LEFT, "left", "Left", Control::SteerLeft, "steer left (centres when released)"),
      controlKey(GLFW_KEY_RIGHT, "right", "Right", Control::SteerRight, "steer right"),
      actionKey(GLFW_KEY_A, "a", "A", Action::ShiftUp),
      actionKey(GLFW_KEY_Z, "z", "Z", Action::ShiftDown),
      actionKey(GLFW_KEY_G, "g", "G", Action::ToggleAutoShift),
      actionKey(GLFW_KEY_M, "m", "M", Action::ModeNext),
      actionKey(GLFW_KEY_C, "c", "C", Action::CameraNext),
      actionKey(GLFW_KEY_P, "p", "P", Action::Pause),
      actionKey(GLFW_KEY_R, "r", "R", Action::RestartStart),
      actionKey(GLFW_KEY_T, "t", "T", Action::RestartLastTiming),
      {GLFW_KEY_H, "h", "H", KeyRole::Help, Action::Count, Control::Count, "show / hide this key help"},
      actionKey(GLFW_KEY_ESCAPE, "esc", "Esc", Action::Quit),
  };
  return table;
}

const KeyBinding* findKey(int glfw_key) {
  for (const KeyBinding& k : keyTable())
    if (k.key == glfw_key) return &k;
  return nullptr;
}

const KeyBinding* findKeyByName(std::string_view name) {
  for (const KeyBinding& k : keyTable())
    if (k.name == name) return &k;
  return nullptr;
}

std::vector<std::string> keyHelpLines() {
  std::vector<std::string> lines;
  for (const KeyBinding& k : keyTable()) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%-6.*s %.*s", int(k.label.size()), k.label.data(),
                  int(k.summary.size()), k.summary.data());
    lines.emplace_back(buf);
  }
  return lines;
}

std::vector<std::string> keyHelpColumns() {
  std::vector<std::string> lines;
  for (const KeyBinding& k : keyTable()) lines.push_back(std::string(k.label) + "\t" + std::string(k.summary));
  return lines;
}

std::string keyNameList() {
  std::string s;
  for (const KeyBinding& k : keyTable()) s += (s.empty() ? "" : ", ") + std::string(k.name);
  return s;
}

}  // namespace game::play
