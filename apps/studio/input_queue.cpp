#include "input_queue.h"

#include <algorithm>

namespace cutaway::studio {

std::vector<InputEvent> InputQueue::takeFrame() {
  std::vector<InputEvent> frame;
  std::vector<int> keys;  // the keys with an event this frame
  bool anyKey = false;
  while (!mPending.empty()) {
    const InputEvent& e = mPending.front();
    if (e.kind == InputEvent::Kind::Char) {
      if (anyKey) break;  // read before the keys of its frame: it waits for the next
    } else {
      if (std::find(keys.begin(), keys.end(), e.key) != keys.end()) break;  // one event of a key a frame
      keys.push_back(e.key);
      anyKey = true;
    }
    frame.push_back(e);
    mPending.pop_front();
  }
  return frame;
}

}  // namespace cutaway::studio
