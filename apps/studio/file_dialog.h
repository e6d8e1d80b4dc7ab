#pragma once
/// A small file chooser drawn with Dear ImGui (Debian's Dear ImGui has none): any part of
/// Studio asks for a path with requestFile(); ui.cpp draws the one open request each frame.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace cutaway::studio {

struct FileRequest {
  std::string title;                    ///< "Open document", "Save As"...
  std::vector<std::string> extensions;  ///< shown files, lower case with the dot; empty: all
  bool save = false;                    ///< a new name may be typed
  std::string defaultName;              ///< initial file name when saving
  std::function<void(const std::filesystem::path&)> chosen;
};

/// Queues a request (replacing an open one).
void requestFile(FileRequest request);
/// Draws the dialog of the open request, if any. Returns whether one is open.
bool drawFileDialog();
/// Whether a file request is open.
bool fileDialogOpen();

}  // namespace cutaway::studio
