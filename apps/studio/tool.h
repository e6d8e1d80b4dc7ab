#pragma once
/// A Studio tool: one file that turns strokes (and drags of its own handles) into Document
/// operations, and describes its overlay (screen-space shapes), its commands (a table) and its
/// settings panel (a list of controls) as data that the window layer draws. Tools never touch
/// OpenGL, Dear ImGui or the window, so their logic is tested without one.
///
/// Adding a tool:
///   1. write tools/<name>_tool.cpp: a Tool subclass in an anonymous namespace and
///      `std::unique_ptr<Tool> make<Name>Tool()` in cutaway::studio (CMake globs tools/*.cpp);
///   2. add its line `CUTAWAY_STUDIO_TOOL(<Name>)` to tools/tool_list.h (toolbar order; key
///      1, 2, ... selects it), which declares and calls the make function.
/// It implements name(), hint() and stroke(); commands() for its buttons and keys, controls()
/// for its settings, overlay() for what it draws, and the pointer and state hooks as needed.

#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "cutaway/geometry/plane.h"
#include "cutaway/geometry/stroke.h"
#include "cutaway/model/model.h"
#include "tool_control.h"

namespace cutaway::studio {

class StudioApp;  // studio_app.h includes this header, so the tool interface names it only

/// Screen-space shapes in view pixels (origin top-left, y down).
struct Overlay {
  struct Line {
    std::vector<Vec2> points;
    Color color{0.1f, 0.1f, 0.15f, 1};
    float width = 2.0f;
    bool closed = false;
    bool dashed = false;
  };
  struct Disc {
    Vec2 center;
    float radius = 6.0f;
    Color color{0.1f, 0.1f, 0.15f, 1};
    bool filled = true;
  };
  /// An axis-aligned square (an anchor handle).
  struct Square {
    Vec2 center;
    float half = 5.0f;  ///< half the side, pixels
    Color color{0.9f, 0.1f, 0.1f, 1};
    bool filled = true;
  };
  struct Label {
    Vec2 at;
    std::string text;
    Color color{0.1f, 0.1f, 0.15f, 1};
  };
  std::vector<Line> lines;
  std::vector<Disc> discs;
  std::vector<Square> squares;
  std::vector<Label> labels;
};

class Tool {
 public:
  virtual ~Tool() = default;
  /// Name in the toolbar and menus, e.g. "Sketch".
  virtual std::string name() const = 0;
  /// What the next stroke will do, for the status line.
  virtual std::string hint(const StudioApp& app) const = 0;
  /// A finished stroke, in view pixels of app.camera().
  virtual void stroke(StudioApp& app, const geometry::Stroke& stroke) = 0;
  /// Left press at `p`: return true to take the drag (a handle of the tool) instead of a stroke.
  virtual bool pointerDown(StudioApp& app, const Vec2& p) { return false; }
  virtual void pointerDrag(StudioApp& app, const Vec2& p) {}
  virtual void pointerUp(StudioApp& app, const Vec2& p) {}
  /// Esc with no stroke in progress: forget pending input. Returns whether there was any.
  virtual bool cancel(StudioApp& app) { return false; }
  /// The tool's commands in toolbar order; StudioApp::command(name) and single-key shortcuts
  /// run them. Studio's own commands may be listed too (app.appCommand("undo")) to show them.
  virtual CommandTable commands(StudioApp& app) { return {}; }
  /// The tool's settings panel, top to bottom.
  virtual ToolControls controls(StudioApp& app) { return {}; }
  virtual void overlay(const StudioApp& app, Overlay& out) const {}
  virtual void activated(StudioApp& app) {}
  virtual void deactivated(StudioApp& app) {}
  /// The Document changed under the tool (undo, redo, open, new): drop stale pending input.
  virtual void documentChanged(StudioApp& app) {}
  /// app.settings() was set (at start and on StudioApp::setSettings()).
  virtual void settingsChanged(StudioApp& app) {}
  /// A model to show instead of the Document's (a live preview), or nullptr.
  virtual const model::Model* preview(const StudioApp& app) const { return nullptr; }
  /// Planes the renderer clips the preview by (RenderOptions::clipPlanes); read after preview().
  virtual std::vector<geometry::Plane> clipPlanes(const StudioApp& app) const { return {}; }
};

/// Every tool, in toolbar order.
std::vector<std::unique_ptr<Tool>> makeTools();

}  // namespace cutaway::studio
