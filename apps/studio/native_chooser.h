#pragma once
/// The desktop's own file chooser (#17 item 4), run as a child process the way tinyfiledialogs
/// does it: zenity (GNOME, and most desktops) or kdialog (KDE), whichever is on the PATH, so
/// Studio links nothing more. The window stays responsive while it is open: the process is
/// polled each frame. Where neither is present, or it fails to start, Studio's own dialog
/// (file_dialog.h) is used.
///
/// CUTAWAY_FILE_CHOOSER=zenity|kdialog|builtin picks one (the end-to-end tests ask for builtin).

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cutaway::studio {

struct FileRequest;

enum class ChooserKind { Builtin, Zenity, Kdialog };

/// The chooser to use: CUTAWAY_FILE_CHOOSER when set (an unknown value means builtin), else
/// zenity or kdialog when on the PATH and a display (DISPLAY or WAYLAND_DISPLAY) is set.
ChooserKind chooserKind();
/// "zenity", "kdialog" or "builtin".
const char* chooserName(ChooserKind kind);

/// The command line that asks `kind` (zenity or kdialog) for a file: the title, the extensions
/// as a filter (with an "All files" one), and for a save the default name in `dir`, with
/// confirmation before replacing a file.
std::vector<std::string> chooserCommand(ChooserKind kind, const FileRequest& request, const std::filesystem::path& dir);

/// A running chooser: its standard output is the chosen path.
class ChooserProcess {
 public:
  enum class Outcome { Running, Chosen, Cancelled, Failed };

  ChooserProcess() = default;
  ChooserProcess(const ChooserProcess&) = delete;  // owns a process and its pipes
  ChooserProcess& operator=(const ChooserProcess&) = delete;

  /// Starts argv[0] (looked up on the PATH); false when it cannot be started.
  bool start(const std::vector<std::string>& argv);
  /// Reads what the process wrote so far and whether it ended, without waiting. Chosen: it
  /// printed a path and exited 0; Cancelled: it exited 1 (the user closed it) without saying it
  /// could not open the display (GTK exits 1 then too); Failed: any other end (a crash, a
  /// missing display, no path printed).
  Outcome poll();
  /// The path it printed (its first line), after Chosen.
  const std::filesystem::path& path() const { return mPath; }
  /// Why it failed, after Failed.
  const std::string& problem() const { return mProblem; }
  /// Ends the process (Esc in Studio, or Studio closing).
  void stop();
  ~ChooserProcess();

 private:
  pid_t mPid = -1;
  int mOut = -1, mErr = -1;
  std::string mOutput, mErrors;
  std::filesystem::path mPath;
  std::string mProblem;
};

}  // namespace cutaway::studio
