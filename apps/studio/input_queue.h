#pragma once
// Key and character events, held until Dear ImGui can tell them apart. Dear ImGui 1.86 samples
// each key once a frame and reads a frame's typed characters before its key presses, so on a
// slow (software-rendered) frame a key pressed twice, pressed and released, or typed between
// characters would be lost or reordered: 13 of 70 BackSpaces 130 ms apart were lost, and a
// BackSpace then a "/" both vanished. The window pushes every event here as it arrives and
// delivers each frame's share before the frame starts.

#include <cstddef>
#include <deque>
#include <vector>

namespace cutaway::studio {

struct InputEvent {
  enum class Kind { Key, Char } kind = Kind::Key;
  int key = 0, scancode = 0, action = 0, mods = 0;  ///< Key: GLFW's values (action 1 press, 0 release, 2 repeat)
  unsigned codepoint = 0;                           ///< Char: the typed character
};

/// Whether a key event moves the caret or edits text (BackSpace, Delete, Enter, Tab, Esc, the
/// arrows, Home, End, Page Up/Down, Insert, or any key with Ctrl or Super): characters typed
/// after it must reach the field in a later frame.
bool editsText(const InputEvent& e);

/// Whether a key event only types (a printable key without Ctrl or Super): any number of them
/// go in one frame.
bool typesOnly(const InputEvent& e);

class InputQueue {
 public:
  void push(const InputEvent& e) { mPending.push_back(e); }
  bool empty() const { return mPending.empty(); }
  std::size_t size() const { return mPending.size(); }
  /// Removes and returns, in order, the events one frame can take: at most one event of each
  /// key but the keys that only type (typesOnly: Dear ImGui reads their characters, and
  /// Studio's shortcuts run as each press is delivered), and no character after a key that
  /// edits text (editsText); the rest wait for the next frame, in order. Typing runs at many
  /// characters a frame; a BackSpace costs two frames (its press, its release).
  std::vector<InputEvent> takeFrame();

 private:
  std::deque<InputEvent> mPending;
};

}  // namespace cutaway::studio
