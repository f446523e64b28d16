// The key table (game/play/keys.cpp): every action and control has a key, no key is bound
// twice, names are unique, and the help lists every key.
#include <gtest/gtest.h>

#include <set>

#include "game/play/keys.h"

namespace game::play {
namespace {

TEST(KeyTable, EveryActionIsReachable) {
  for (const input::ActionInfo& a : input::actionList()) {
    bool found = false;
    for (const KeyBinding& k : keyTable()) found |= k.role == KeyRole::Action && k.action == a.action;
    EXPECT_TRUE(found) << "no key for action " << a.name;
  }
  for (size_t c = 0; c < size_t(Control::Count); ++c) {
    bool found = false;
    for (const KeyBinding& k : keyTable()) found |= k.role == KeyRole::Control && size_t(k.control) == c;
    EXPECT_TRUE(found) << "no key for control " << c;
  }
}

TEST(KeyTable, NoKeyOrNameTwice) {
  std::set<int> codes;
  std::set<std::string_view> names;
  for (const KeyBinding& k : keyTable()) {
    EXPECT_TRUE(codes.insert(k.key).second) << "key " << k.name << " bound twice";
    EXPECT_TRUE(names.insert(k.name).second) << "name " << k.name << " used twice";
    EXPECT_FALSE(k.summary.empty()) << k.name;
    EXPECT_EQ(findKey(k.key), &k);
    EXPECT_EQ(findKeyByName(k.name), &k);
  }
}

TEST(KeyTable, HelpListsEveryKey) {
  const auto lines = keyHelpLines();
  ASSERT_EQ(lines.size(), keyTable().size());
  for (size_t i = 0; i < lines.size(); ++i)
    EXPECT_NE(lines[i].find(std::string(keyTable()[i].summary)), std::string::npos) << lines[i];
  EXPECT_EQ(findKeyByName("nonsense"), nullptr);
  EXPECT_NE(keyNameList().find("esc"), std::string::npos);
}

}  // namespace
}  // namespace game::play
