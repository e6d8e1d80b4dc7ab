#include "tool.h"

namespace cutaway::studio {

std::vector<std::unique_ptr<Tool>> makeTools() {
  std::vector<std::unique_ptr<Tool>> tools;
  // One line per tool, in toolbar order: each declares the make function its file defines.
  { extern std::unique_ptr<Tool> makeSketchTool(); tools.push_back(makeSketchTool()); }
  { extern std::unique_ptr<Tool> makeCutExplorerTool(); tools.push_back(makeCutExplorerTool()); }
  return tools;
}

}  // namespace cutaway::studio
