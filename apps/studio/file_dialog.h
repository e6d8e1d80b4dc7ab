#pragma once
/// A small file chooser drawn with Dear ImGui (Debian's Dear ImGui has none): any part of
/// Studio asks for a path with requestFile(); ui.cpp draws the one open request each frame.
/// It is opaque, its name field is framed and takes the keys at once (again after a "No such
/// file"), Tab completes the name, Enter chooses, Esc cancels.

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

/// Tab completion of a typed name or path: `typed` relative to `dir` (or absolute) extended by
/// the longest prefix that all the entries it may name share (folders, and files with one of
/// `extensions`, or all files; hidden ones only when `typed` names them); a folder completed
/// in full gets its "/". Unchanged when nothing matches.
std::string completePath(const std::filesystem::path& dir, const std::string& typed, const std::vector<std::string>& extensions);

}  // namespace cutaway::studio
