#pragma once
/// Studio's Dear ImGui interface: menu bar, toolbar (tools, their buttons and settings), the
/// regions panel, the status line, dialogs (messages, unsaved changes, recovery, progress,
/// files), the help overlay and the tools' overlays over the 3D view.

#include <filesystem>
#include <optional>

#include "studio_app.h"

namespace cutaway::studio {

struct UiState {
  /// Set when the user asks for a screenshot; main.cpp writes it after the frame is drawn.
  std::optional<std::filesystem::path> screenshot;
  double frameMs = 0;  ///< last frame time, shown on the status line
  std::size_t triangles = 0;
  bool closeMenus = false;  ///< a key closed the open menu; drawUi closes it in the next frame
};

/// Builds this frame's interface (between ImGui::NewFrame and ImGui::Render).
void drawUi(StudioApp& app, UiState& ui);
/// A key press (GLFW key and modifiers), handled as it arrives: Dear ImGui 1.86 samples keys
/// once a frame and would miss a press and release between two frames. Answers the open
/// dialog first, then the shortcuts (see the help overlay). Returns whether it was used.
bool handleKey(StudioApp& app, UiState& ui, int key, int mods);
/// Every shortcut, for the help overlay and docs: {keys, what}.
const std::vector<std::pair<const char*, const char*>>& shortcutList();

}  // namespace cutaway::studio
