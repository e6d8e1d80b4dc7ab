#pragma once
/// Draws a tool's controls (tool_control.h) with Dear ImGui, inside the current window, and
/// calls their set functions when the user changes them.

#include "tool_control.h"

namespace cutaway::studio {

void drawControls(const ToolControls& controls);

}  // namespace cutaway::studio
