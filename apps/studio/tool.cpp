#include "tool.h"

namespace cutaway::studio {

std::vector<std::unique_ptr<Tool>> makeTools() {
  std::vector<std::unique_ptr<Tool>> tools;
  tools.push_back(makeSketchTool());
  tools.push_back(makeCutExplorerTool());
  return tools;
}

}  // namespace cutaway::studio
