#include "tool.h"

namespace cutaway::studio {

// The make function of every tool in tools/tool_list.h.
#define CUTAWAY_STUDIO_TOOL(Name) std::unique_ptr<Tool> make##Name##Tool();
#include "tools/tool_list.h"
#undef CUTAWAY_STUDIO_TOOL

std::vector<std::unique_ptr<Tool>> makeTools() {
  std::vector<std::unique_ptr<Tool>> tools;
#define CUTAWAY_STUDIO_TOOL(Name) tools.push_back(make##Name##Tool());
#include "tools/tool_list.h"
#undef CUTAWAY_STUDIO_TOOL
  return tools;
}

}  // namespace cutaway::studio
