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
};

/// Builds this frame's interface (between ImGui::NewFrame and ImGui::Render).
void drawUi(StudioApp& app, UiState& ui);
/// Keyboard shortcuts (when no text field has the keyboard); see the help overlay.
void handleShortcuts(StudioApp& app, UiState& ui);
/// Every shortcut, for the help overlay and docs: {keys, what}.
const std::vector<std::pair<const char*, const char*>>& shortcutList();

}  // namespace cutaway::studio
