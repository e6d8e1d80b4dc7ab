#pragma once
/// Draws a tool's controls (tool_control.h) with Dear ImGui, inside the current window, and
/// calls their set functions when the user changes them.

#include <string>

#include "tool_control.h"

namespace cutaway::studio {

void drawControls(const ToolControls& controls);

/// A color swatch whose picker edits a copy of `current`; true once, when the user lets go
/// after changing it, with the new color in `out` (the alpha of `current` kept). One edit at a
/// time is tracked, by the widget's ImGui id.
bool colorEditOnRelease(const char* label, const Color& current, Color& out);

/// A text field that edits a copy of `current`; true once, when the user presses Enter or
/// leaves the field after changing it, with the new text in `out`. Esc gives the old text back.
bool textEditOnRelease(const char* label, const std::string& current, std::string& out);

}  // namespace cutaway::studio
