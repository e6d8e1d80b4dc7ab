// The window's input queue: what each frame hands Dear ImGui, so no key event is lost or
// reordered however fast keys come (#17 item 4).

#include "input_queue.h"

#include <gtest/gtest.h>

#include <string>

namespace cutaway::studio {
namespace {

constexpr int kBackspace = 259, kPress = 1, kRelease = 0;  // GLFW's values

InputEvent keyEvent(int key, int action) { return InputEvent{InputEvent::Kind::Key, key, 0, action, 0, 0}; }
InputEvent charEvent(char c) { return InputEvent{InputEvent::Kind::Char, 0, 0, 0, 0, unsigned(c)}; }

// A text field as Dear ImGui 1.86 edits it in one frame: the frame's characters first, then its
// key presses (a BackSpace deletes the last character); a key counts once a frame.
void imguiFrame(std::string& text, const std::vector<InputEvent>& events) {
  for (const auto& e : events)
    if (e.kind == InputEvent::Kind::Char) text += char(e.codepoint);
  for (const auto& e : events)
    if (e.kind == InputEvent::Kind::Key && e.key == kBackspace && e.action == kPress && !text.empty()) text.pop_back();
}

TEST(InputQueue, LettersTypeSeveralCharactersAFrame) {
  // "cat" typed between two frames: key down, character, key up for each letter. Only an
  // editing key holds characters back, so the word arrives in one frame.
  InputQueue q;
  for (char c : std::string("cat")) {
    q.push(keyEvent(65 + (c - 'a'), kPress));
    q.push(charEvent(c));
    q.push(keyEvent(65 + (c - 'a'), kRelease));
  }
  EXPECT_EQ(q.takeFrame().size(), 9u) << "the keys that only type hold nothing back";
  EXPECT_TRUE(q.empty());
  EXPECT_FALSE(editsText(keyEvent(65, kPress)));
  EXPECT_TRUE(editsText(keyEvent(kBackspace, kPress)));
  EXPECT_TRUE(editsText(InputEvent{InputEvent::Kind::Key, 65, 0, kPress, 0x2, 0})) << "Ctrl+A";
}

TEST(InputQueue, ACtrlPressWaitsForTheFrameAfterTypedCharacters) {
  // 'a' then Ctrl+S between two frames: with Ctrl down at the frame's start a text field drops
  // the frame's characters, so the Ctrl press goes in the next frame.
  constexpr int kLeftControl = 341, kS = 83;
  InputQueue q;
  q.push(charEvent('a'));
  q.push(keyEvent(kLeftControl, kPress));
  q.push(InputEvent{InputEvent::Kind::Key, kS, 0, kPress, 0x2, 0});
  EXPECT_EQ(q.takeFrame().size(), 1u);
  EXPECT_EQ(q.takeFrame().size(), 2u) << "Ctrl, then S with Ctrl, together";
}

TEST(InputQueue, EachFrameTakesOneEventOfAKeyAndNoCharacterAfterAKey) {
  InputQueue q;
  q.push(charEvent('a'));
  q.push(charEvent('b'));
  q.push(keyEvent(kBackspace, kPress));
  q.push(keyEvent(kBackspace, kRelease));  // same key: next frame
  q.push(charEvent('c'));
  auto f1 = q.takeFrame();
  ASSERT_EQ(f1.size(), 3u);
  EXPECT_EQ(f1[0].codepoint, unsigned('a'));
  EXPECT_EQ(f1[2].kind, InputEvent::Kind::Key);
  auto f2 = q.takeFrame();
  ASSERT_EQ(f2.size(), 1u) << "a character after a key waits for the frame after the key's";
  EXPECT_EQ(f2[0].action, kRelease);
  auto f3 = q.takeFrame();
  ASSERT_EQ(f3.size(), 1u);
  EXPECT_EQ(f3[0].codepoint, unsigned('c'));
  EXPECT_TRUE(q.empty());
  EXPECT_TRUE(q.takeFrame().empty());
}

TEST(InputQueue, AHundredFastEventsAllReachTheField) {
  // The case, all between two frames: typing, then BackSpaces, then more typing. Fed
  // straight to a frame, the field keeps one BackSpace and the wrong order; through the queue,
  // frame by frame, it ends as typed.
  std::vector<InputEvent> typed;
  std::string expected;
  for (int round = 0; round < 8; ++round) {
    // As a keyboard (and xdotool) types: the letter's key goes down, its character, the key up.
    for (char c : std::string("cutaway")) {
      typed.push_back(keyEvent(65 + (c - 'a'), kPress));
      typed.push_back(charEvent(c));
      typed.push_back(keyEvent(65 + (c - 'a'), kRelease));
      expected += c;
    }
    for (int i = 0; i < 3; ++i) {
      typed.push_back(keyEvent(kBackspace, kPress));
      typed.push_back(keyEvent(kBackspace, kRelease));
      expected.pop_back();
    }
    typed.push_back(charEvent('/')), expected += '/';
  }
  ASSERT_GE(typed.size(), 100u);
  std::string direct;
  imguiFrame(direct, typed);
  EXPECT_NE(direct, expected) << "without the queue, one frame loses and reorders them";
  InputQueue q;
  for (const auto& e : typed) q.push(e);
  std::string field;
  int frames = 0;
  while (!q.empty() && frames < 1000) imguiFrame(field, q.takeFrame()), ++frames;
  EXPECT_EQ(field, expected);
  EXPECT_LE(frames, 8 * (2 * 3 + 1) + 1) << "two frames a BackSpace, the letters at once";
}

}  // namespace
}  // namespace cutaway::studio
