#include "command.h"

#include <algorithm>

namespace cutaway::studio {

bool runCommand(const CommandTable& table, std::string_view name) {
  const auto c = std::find_if(table.begin(), table.end(), [&](const Command& x) { return x.name == name; });
  if (c == table.end()) return false;
  if (c->run) c->run();
  return true;
}

const Command* findShortcut(const CommandTable& table, std::string_view key) {
  const auto c = std::find_if(table.begin(), table.end(), [&](const Command& x) { return x.shortcut == key; });
  return c == table.end() ? nullptr : &*c;
}

}  // namespace cutaway::studio
