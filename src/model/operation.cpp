#include "cutaway/model/operation.h"

#include <map>
#include <mutex>

#include "cutaway/error.h"

namespace cutaway::model {

using HandlerMap = std::map<std::string, OperationHandler>;
void addRegionOperations(HandlerMap& handlers);  // region_operations.cpp
void addCutOperations(HandlerMap& handlers);     // cut/cut_operations.cpp
void addSketchOperations(HandlerMap& handlers);  // sketch/sketch_operations.cpp

namespace {

struct Registry {
  std::mutex mutex;
  HandlerMap handlers;
};

// Built on first use, with the built-in operations added explicitly (static self-registration
// would be dropped by the linker from a static library).
Registry& registry() {
  static Registry* r = [] {
    auto* reg = new Registry;
    addRegionOperations(reg->handlers);
    addCutOperations(reg->handlers);
    addSketchOperations(reg->handlers);
    return reg;
  }();
  return *r;
}

}  // namespace

void registerOperation(const std::string& type, OperationHandler handler) {
  auto& reg = registry();
  std::lock_guard<std::mutex> lock(reg.mutex);
  reg.handlers[type] = std::move(handler);
}

std::vector<std::string> operationTypes() {
  auto& reg = registry();
  std::lock_guard<std::mutex> lock(reg.mutex);
  std::vector<std::string> names;
  for (const auto& [name, h] : reg.handlers) names.push_back(name);
  return names;
}

void applyOperation(Model& model, const Operation& op, const OperationContext& ctx) {
  OperationHandler handler;
  {
    auto& reg = registry();
    std::lock_guard<std::mutex> lock(reg.mutex);
    auto it = reg.handlers.find(op.type);
    if (it == reg.handlers.end()) {
      std::string known;
      for (const auto& [name, h] : reg.handlers) known += (known.empty() ? "" : ", ") + name;
      throw Error(ErrorCode::InvalidArgument, "unknown operation '" + op.type + "' (known: " + known + ")");
    }
    handler = it->second;
  }
  // Work on a copy so a throwing handler leaves the model untouched; copies are cheap
  // (shared surfaces, copy-on-write volume bricks).
  Model next = model;
  handler(next, op, ctx);
  model = std::move(next);
}

}  // namespace cutaway::model
