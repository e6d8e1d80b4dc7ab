#include "input_queue.h"

#include <algorithm>

namespace cutaway::studio {

namespace {
// GLFW's values (this file does not include GLFW): printable keys are below 256 (Space 32 ..
// the world keys 161, 162); Escape .. End are Enter, Tab, BackSpace, Insert, Delete, the
// arrows, Page Up/Down, Home and End; the Ctrl and Super keys and modifier bits.
constexpr int kFirstNonPrintable = 256, kEscape = 256, kEnd = 269, kKeypadEnter = 335;
constexpr int kLeftControl = 341, kLeftSuper = 343, kRightControl = 345, kRightSuper = 347;
constexpr int kModControl = 0x2, kModSuper = 0x8;

// A Ctrl or Super key, or a key pressed with one of them held.
bool withCtrl(const InputEvent& e) {
  return e.key == kLeftControl || e.key == kRightControl || e.key == kLeftSuper || e.key == kRightSuper || (e.mods & (kModControl | kModSuper));
}
}  // namespace

bool editsText(const InputEvent& e) {
  return e.kind == InputEvent::Kind::Key && ((e.key >= kEscape && e.key <= kEnd) || e.key == kKeypadEnter || (e.mods & (kModControl | kModSuper)));
}

bool typesOnly(const InputEvent& e) { return e.kind == InputEvent::Kind::Key && e.key < kFirstNonPrintable && !(e.mods & (kModControl | kModSuper)); }

std::vector<InputEvent> InputQueue::takeFrame() {
  std::vector<InputEvent> frame;
  std::vector<int> keys;  // the keys with an event this frame
  bool edited = false;    // an editing key is in this frame
  bool typed = false;     // a character is in this frame
  while (!mPending.empty()) {
    const InputEvent& e = mPending.front();
    if (e.kind == InputEvent::Kind::Char) {
      if (edited) break;  // read before the frame's keys: it waits for the next
      typed = true;
    } else if (!typesOnly(e)) {
      // With Ctrl or Super down at the frame's start a text field drops the frame's characters.
      if (typed && withCtrl(e)) break;
      if (std::find(keys.begin(), keys.end(), e.key) != keys.end()) break;  // one event of a key a frame
      keys.push_back(e.key);
      edited = edited || editsText(e);
    }
    frame.push_back(e);
    mPending.pop_front();
  }
  return frame;
}

}  // namespace cutaway::studio
