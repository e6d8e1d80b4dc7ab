#pragma once
/// A tool's settings panel as data: a list of controls, each bound to the tool's own state by
/// get and set functions. The window layer (control_panel.cpp) draws any list with Dear ImGui;
/// tests read and set the values without a window. A list is rebuilt each time it is asked for
/// (Tool::controls()), so its functions may capture the tool and the app.

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "cutaway/geometry/types.h"

namespace cutaway::studio {

struct ToolControl {
  /// The label as read-only text.
  struct Text {};
  struct Separator {};
  struct IntSlider {
    int min = 0, max = 100;
    std::string format = "%d";
    std::function<int()> get;
    std::function<void(int)> set;
  };
  struct FloatSlider {
    float min = 0, max = 1;
    std::string format = "%.3f";
    std::function<float()> get;
    std::function<void(float)> set;
  };
  struct Checkbox {
    std::function<bool()> get;
    std::function<void(bool)> set;
  };
  /// One radio button; a group is several, each selecting its own value.
  struct Radio {
    std::function<bool()> selected;
    std::function<void()> select;  ///< called on every press, also of the selected one
  };
  /// One of several options (a combo box).
  struct Choice {
    std::vector<std::string> options;
    std::function<int()> get;
    std::function<void(int)> set;
  };
  /// A color swatch with a picker. `set` is called on every change, or, with `onRelease`, once
  /// when the user lets go of the picker (for a color that records an undoable operation: one
  /// set_material per edit, not one per drag step).
  struct ColorEdit {
    std::function<Color()> get;
    std::function<void(const Color&)> set;
    bool onRelease = false;
  };
  /// 1 to 4 numbers in a row under the label, set when the user presses Enter.
  struct Numbers {
    int count = 4;
    std::string format = "%.3f";
    std::function<std::vector<float>()> get;
    std::function<void(const std::vector<float>&)> set;
  };
  /// A button showing "label: file name" (or "(none)") that asks for a file with a dialog.
  struct FilePath {
    std::string dialogTitle;
    std::vector<std::string> extensions;  ///< lower case with the dot; empty: all files
    std::function<std::filesystem::path()> get;
    std::function<void(const std::filesystem::path&)> set;
  };
  struct Button {
    std::function<void()> press;
  };
  using Kind = std::variant<Text, Separator, IntSlider, FloatSlider, Checkbox, Radio, Choice, ColorEdit, Numbers, FilePath, Button>;

  std::string label;
  Kind kind;
  std::string tooltip = {};  ///< shown while the pointer is over it (every control has one: a test checks)
};
using ToolControls = std::vector<ToolControl>;

/// The control of kind T labelled `label` in `controls` (its kind's data), or nullptr.
template <class T>
T* findControl(ToolControls& controls, std::string_view label) {
  for (ToolControl& c : controls)
    if (c.label == label)
      if (T* kind = std::get_if<T>(&c.kind)) return kind;
  return nullptr;
}

}  // namespace cutaway::studio
