#pragma once
/// Commands as a table: what a toolbar button, a key or StudioApp::command(name) runs. Studio's
/// own commands (StudioApp::appCommands()) and each tool's (Tool::commands()) are such tables,
/// rebuilt when asked for, so `enabled` is current and `run` may capture the tool and the app.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace cutaway::studio {

struct Command {
  std::string name;      ///< what StudioApp::command() takes, e.g. "create"
  std::string label;     ///< the toolbar button's text; empty: no button (key and name only)
  std::string shortcut;  ///< the key, e.g. "C", "Enter", "Ctrl+Z"; a single key (no Ctrl) runs it
  std::string tooltip;
  bool enabled = true;  ///< greys the button out; running it by name or key still works
  std::function<void()> run;
};
using CommandTable = std::vector<Command>;

/// Runs the command called `name` in `table`. Returns false when there is none.
bool runCommand(const CommandTable& table, std::string_view name);
/// The command whose shortcut is the single key `key` ("C", "Enter"), or nullptr.
const Command* findShortcut(const CommandTable& table, std::string_view key);

}  // namespace cutaway::studio
