#include "ui.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_internal.h>  // ClosePopupsExceptModals, GetTopMostPopupModal (1.86 has no public call)

#include <cmath>
#include <cstdio>
#include <optional>
#include <nlohmann/json.hpp>

#include "control_panel.h"
#include "file_dialog.h"

namespace cutaway::studio {

namespace fs = std::filesystem;

namespace {

// The standard views on the keypad, as in Blender: 1 front, 3 right, 7 top (Ctrl: the
// opposite side), 9 iso. One table for the View menu and the keys.
struct PresetKey {
  ViewPreset preset;
  const char* label;
  const char* keyName;
  int key;
  bool ctrl;
};
const std::vector<PresetKey>& viewPresetKeys() {
  static const std::vector<PresetKey> keys = {
      {ViewPreset::Front, "Front", "Numpad 1", GLFW_KEY_KP_1, false}, {ViewPreset::Back, "Back", "Ctrl+Numpad 1", GLFW_KEY_KP_1, true},
      {ViewPreset::Right, "Right", "Numpad 3", GLFW_KEY_KP_3, false}, {ViewPreset::Left, "Left", "Ctrl+Numpad 3", GLFW_KEY_KP_3, true},
      {ViewPreset::Top, "Top", "Numpad 7", GLFW_KEY_KP_7, false},     {ViewPreset::Bottom, "Bottom", "Ctrl+Numpad 7", GLFW_KEY_KP_7, true},
      {ViewPreset::Iso, "Iso (front, right, top)", "Numpad 9", GLFW_KEY_KP_9, false},
  };
  return keys;
}

std::optional<ViewPreset> keypadPreset(int key, bool ctrl) {
  for (const PresetKey& k : viewPresetKeys())
    if (k.key == key && (k.ctrl == ctrl || k.preset == ViewPreset::Iso)) return k.preset;
  return std::nullopt;
}

ImU32 toU32(const Color& c) { return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, c.a)); }

std::string hex(const Color& c) {
  char buf[8];
  auto b = [](float v) { return int(std::lround(std::clamp(v, 0.0f, 1.0f) * 255)); };
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", b(c.r), b(c.g), b(c.b));
  return buf;
}

// The name a Command's shortcut gives a key without Ctrl ("C", "Enter"), or "" for the keys
// tools cannot take.
std::string keyName(int key) {
  if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z) return std::string(1, char('A' + (key - GLFW_KEY_A)));
  switch (key) {
    case GLFW_KEY_ENTER:
    case GLFW_KEY_KP_ENTER: return "Enter";
    case GLFW_KEY_SPACE: return "Space";
    case GLFW_KEY_DELETE: return "Delete";
    case GLFW_KEY_BACKSPACE: return "Backspace";
    default: return "";
  }
}

// The chooser after StudioApp::requestOpenChooser (unsaved changes were asked about already).
void openDialog(StudioApp& app) {
  requestFile({"Open a document, or import a mesh", {".json", ".obj", ".ply", ".stl", ".glb", ".gltf"}, false, "",
               [&app](const fs::path& p) { app.openAny(p); }});
}
void saveAsDialog(StudioApp& app) {
  const std::string name = app.documentPath().empty() ? "untitled.json" : app.documentPath().filename().string();
  requestFile({"Save the document as", {".json"}, true, name, [&app](const fs::path& p) {
                 fs::path q = p;
                 if (q.extension().empty()) q += ".json";
                 if (app.saveAs(q) && app.pendingAction()) app.resolvePending(StudioApp::Answer::Discard);
               }});
}
void importDialog(StudioApp& app) {
  requestFile({"Import a mesh as a new region, or a label map (.nrrd, a 3D Slicer segmentation) as a region per label",
               {".obj", ".ply", ".stl", ".glb", ".gltf", ".nrrd", ".nhdr"}, false, "", [&app](const fs::path& p) { app.importMesh(p); }});
}
void exportDialog(StudioApp& app) {
  requestFile({"Export the model by extension: meshes .obj .ply .stl .glb, volumes .nrrd (label map and colors) .vdb",
               {".obj", ".ply", ".stl", ".glb", ".nrrd", ".vdb"}, true, app.exportName(),
               [&app](const fs::path& p) { app.exportModel(p); }});
}
void screenshotDialog(UiState& ui) {
  requestFile({"Save a screenshot (PNG)", {".png"}, true, "screenshot.png", [&ui](const fs::path& p) {
                 fs::path q = p;
                 if (q.extension() != ".png") q += ".png";
                 ui.screenshot = q;
               }});
}

void menuBar(StudioApp& app, UiState& ui) {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("New", "Ctrl+N")) app.requestNew();
    if (ImGui::MenuItem("Open...", "Ctrl+O")) app.requestOpenChooser();
    if (ImGui::BeginMenu("Open recent", !app.recentFiles().empty())) {
      for (const auto& p : app.recentFiles())
        if (ImGui::MenuItem(p.string().c_str())) app.requestOpen(p);
      ImGui::EndMenu();
    }
    if (ImGui::MenuItem("Save", "Ctrl+S")) app.save();
    if (ImGui::MenuItem("Save As...", "Ctrl+Shift+S")) saveAsDialog(app);
    ImGui::Separator();
    if (ImGui::MenuItem("Import mesh...", "Ctrl+I")) importDialog(app);
    if (ImGui::MenuItem("Export...", "Ctrl+E")) exportDialog(app);
    if (ImGui::MenuItem("Screenshot...", "F12")) screenshotDialog(ui);
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) app.requestQuit();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    if (ImGui::MenuItem("Undo", "Ctrl+Z", false, app.canUndo())) app.undo();
    if (ImGui::MenuItem("Redo", "Ctrl+Shift+Z", false, app.canRedo())) app.redo();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    if (ImGui::MenuItem("Frame the model", "F")) app.frame();
    if (ImGui::MenuItem("Reset the view", "Home")) app.resetView();
    if (ImGui::BeginMenu("Look from")) {
      for (const PresetKey& k : viewPresetKeys())
        if (ImGui::MenuItem(k.label, k.keyName)) app.showPreset(k.preset);
      ImGui::EndMenu();
    }
    bool trackball = app.orbitMode == OrbitMode::Trackball;
    if (ImGui::MenuItem("Trackball rotation (may roll)", nullptr, &trackball)) app.orbitMode = trackball ? OrbitMode::Trackball : OrbitMode::Turntable;
    ImGui::MenuItem("Toon shading", "T", &app.toon);
    ImGui::MenuItem("Silhouettes", "L", &app.silhouettes);
    ImGui::MenuItem("Hidden lines (broken)", nullptr, &app.hiddenLines, app.silhouettes);
    if (ImGui::MenuItem("X-ray", "Alt+Z", app.xray)) app.command("xray");
    if (ImGui::BeginMenu("Particles")) {
      const char* names[] = {"Off (cut faces show them)", "Billboards", "Capsules"};
      for (int i = 0; i < 3; ++i)
        if (ImGui::MenuItem(names[i], nullptr, app.particles == i)) app.particles = i;
      ImGui::EndMenu();
    }
    ImGui::MenuItem("Shortcuts", "F1", &app.showHelp);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Tools")) {
    for (std::size_t i = 0; i < app.tools().size(); ++i)
      if (ImGui::MenuItem(app.tools()[i]->name().c_str(), std::to_string(i + 1).c_str(), app.toolIndex() == i)) app.setTool(i);
    ImGui::EndMenu();
  }
  const std::string title = (app.documentPath().empty() ? std::string("untitled") : app.documentPath().filename().string()) + (app.dirty() ? " *" : "");
  ImGui::SameLine(ImGui::GetWindowWidth() - ImGui::CalcTextSize(title.c_str()).x - 16);
  ImGui::TextDisabled("%s", title.c_str());
  ImGui::EndMainMenuBar();
}

void toolbar(StudioApp& app) {
  const float top = ImGui::GetFrameHeight();
  ImGui::SetNextWindowPos(ImVec2(0, top), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(210, 0), ImGuiCond_Always);
  ImGui::Begin("Tools", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_AlwaysAutoResize);
  for (std::size_t i = 0; i < app.tools().size(); ++i) {
    if (i) ImGui::SameLine();
    const bool sel = app.toolIndex() == i;
    if (sel) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
    if (ImGui::Button(app.tools()[i]->name().c_str())) app.setTool(i);
    if (sel) ImGui::PopStyleColor();
  }
  ImGui::Separator();
  for (const Command& b : app.tool().commands(app)) {
    if (b.label.empty()) continue;
    const bool enabled = b.enabled && !app.job();  // a second Create while one runs would record it twice
    if (!enabled) ImGui::BeginDisabled();
    if (ImGui::Button(b.label.c_str(), ImVec2(-1, 30))) app.command(b.name);
    if (!enabled) ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("%s%s%s%s", b.tooltip.c_str(), b.shortcut.empty() ? "" : "  (", b.shortcut.c_str(), b.shortcut.empty() ? "" : ")");
  }
  if (ImGui::CollapsingHeader("Settings")) drawControls(app.tool().controls(app));
  ImGui::End();
}

// An operation of type `type` on region `name`, its other parameters to be added.
model::Operation regionOp(const char* type, const std::string& name) {
  model::Operation op;
  op.type = type;
  op.params["region"] = name;
  return op;
}

float regionsPanel(StudioApp& app) {
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(size.x - 250, ImGui::GetFrameHeight()), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(250, 0), ImGuiCond_Always);
  ImGui::Begin("Regions", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_AlwaysAutoResize);
  const auto& regions = app.model().regions();
  // Applied after the list is drawn: an operation replaces the model the list walks over.
  std::optional<model::Operation> pending;
  if (regions.empty()) ImGui::TextDisabled("No regions yet");
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const model::Region& r = regions[i];
    ImGui::PushID(int(i));
    // The color picker edits a local copy; one set_material operation when the edit ends.
    Color picked;
    if (colorEditOnRelease("##color", r.material.color, picked)) {
      model::Operation op = regionOp("set_material", r.name);
      op.params["color"] = hex(Color{picked.r, picked.g, picked.b, 1});
      pending = std::move(op);
    }
    ImGui::SameLine();
    bool visible = r.visible;
    if (ImGui::Checkbox("##visible", &visible)) {
      model::Operation op = regionOp("set_flags", r.name);
      op.params["visible"] = visible;
      pending = std::move(op);
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Visible");
    ImGui::SameLine();
    // The name, editable: Enter (or leaving the field) renames the region, one undoable step.
    std::string name;
    ImGui::SetNextItemWidth(i > 0 ? 95 : 170);
    if (textEditOnRelease("##name", r.name, name)) {
      model::Operation op = regionOp("rename_region", r.name);
      op.params["name"] = name;
      pending = std::move(op);
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("The region's name: type a new one and press Enter");
    if (i > 0) {
      ImGui::SameLine(170);
      int hollow = r.hollowWhenCut ? 1 : 0;
      ImGui::SetNextItemWidth(70);
      if (ImGui::Combo("##cut", &hollow, "filled\0hollow\0")) {
        model::Operation op = regionOp("set_flags", r.name);
        op.params["hollow_when_cut"] = hollow == 1;
        pending = std::move(op);
      }
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("When cut: a filled section, or a hole in the region around it");
    }
    ImGui::PopID();
  }
  const float bottom = ImGui::GetWindowPos().y + ImGui::GetWindowHeight();
  ImGui::End();
  if (pending) app.apply(std::move(*pending));
  return bottom;
}

// The operations of the document, the undone ones greyed; a click steps back (or forward) to
// just after that operation.
void historyPanel(StudioApp& app, float top) {
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(size.x - 250, top + 4), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(250, 0), ImGuiCond_Always);
  if (!ImGui::Begin("History", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    return;
  }
  std::size_t applied = 0;
  const std::vector<const model::Operation*> list = app.historyList(applied);
  std::optional<std::size_t> step;  // applied after the list is drawn: stepping replaces what it shows
  if (ImGui::Selectable("(start)", applied == 0)) step = 0;
  ImGui::BeginChild("##ops", ImVec2(0, std::min(240.0f, ImGui::GetTextLineHeightWithSpacing() * float(list.size() + 1))));
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string label = std::to_string(i + 1) + ". " + StudioApp::describe(*list[i]);
    if (i >= applied) ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::PushID(int(i));
    if (ImGui::Selectable(label.c_str(), i + 1 == applied)) step = i + 1;
    ImGui::PopID();
    if (i >= applied) ImGui::PopStyleColor();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip(i < applied ? "Step back to just after this operation" : "Redo up to this operation");
  }
  ImGui::EndChild();
  ImGui::End();
  if (step) app.stepTo(*step);
}

void statusLine(StudioApp& app, const UiState& ui) {
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  const float h = ImGui::GetFrameHeight() + 8;
  ImGui::SetNextWindowPos(ImVec2(0, size.y - h), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(size.x, h), ImGuiCond_Always);
  ImGui::Begin("##status", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
  ImGui::TextUnformatted(app.statusLine().c_str());
  char right[96];
  std::snprintf(right, sizeof(right), "%zu triangles  %.0f ms", ui.triangles, ui.frameMs);
  ImGui::SameLine(std::max(ImGui::GetCursorPosX() + 20, size.x - ImGui::CalcTextSize(right).x - 16));
  ImGui::TextDisabled("%s", right);
  ImGui::End();
}

void overlays(StudioApp& app) {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  Overlay o;
  app.tool().overlay(app, o);
  const ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
  auto pt = [&](const Vec2& p) { return ImVec2(float(p.x()) / scale.x, float(p.y()) / scale.y); };
  for (const auto& l : o.lines) {
    const std::size_t n = l.points.size();
    if (n < 2) continue;
    const std::size_t segs = l.closed ? n : n - 1;
    if (!l.dashed) {
      std::vector<ImVec2> pts;
      for (const auto& p : l.points) pts.push_back(pt(p));
      dl->AddPolyline(pts.data(), int(pts.size()), toU32(l.color), l.closed ? ImDrawFlags_Closed : 0, l.width);
      continue;
    }
    for (std::size_t i = 0; i < segs; ++i) {
      const Vec2 a = l.points[i], b = l.points[(i + 1) % n];
      const double len = (b - a).norm();
      for (double t = 0; t < len; t += 12) {
        const Vec2 p = a + (b - a) * (t / len), q = a + (b - a) * (std::min(t + 6, len) / len);
        dl->AddLine(pt(p), pt(q), toU32(l.color), l.width);
      }
    }
  }
  for (const auto& d : o.discs) {
    if (d.filled) dl->AddCircleFilled(pt(d.center), d.radius, toU32(d.color));
    else dl->AddCircle(pt(d.center), d.radius, toU32(d.color), 0, 2);
    dl->AddCircle(pt(d.center), d.radius, IM_COL32(255, 255, 255, 200), 0, 1.5f);
  }
  for (const auto& q : o.squares) {
    const ImVec2 c = pt(q.center);
    const ImVec2 lo(c.x - q.half, c.y - q.half), hi(c.x + q.half, c.y + q.half);
    if (q.filled) dl->AddRectFilled(lo, hi, toU32(q.color));
    else dl->AddRect(lo, hi, toU32(q.color), 0, 0, 2);
    dl->AddRect(lo, hi, IM_COL32(255, 255, 255, 220), 0, 0, 1.5f);
  }
  for (const auto& t : o.labels) dl->AddText(pt(t.at), toU32(t.color), t.text.c_str());
  if (const auto mark = app.errorMark()) {
    // Where the last refusal pointed: a red ring and cross, above every window and the dimming.
    ImDrawList* top = ImGui::GetForegroundDrawList();
    const ImVec2 c = pt(*mark);
    top->AddCircle(c, 16.0f, IM_COL32(255, 255, 255, 230), 0, 5.0f);
    top->AddCircle(c, 16.0f, IM_COL32(220, 30, 30, 255), 0, 3.0f);
    top->AddLine(ImVec2(c.x - 24, c.y), ImVec2(c.x - 8, c.y), IM_COL32(220, 30, 30, 255), 2.0f);
    top->AddLine(ImVec2(c.x + 8, c.y), ImVec2(c.x + 24, c.y), IM_COL32(220, 30, 30, 255), 2.0f);
    top->AddLine(ImVec2(c.x, c.y - 24), ImVec2(c.x, c.y - 8), IM_COL32(220, 30, 30, 255), 2.0f);
    top->AddLine(ImVec2(c.x, c.y + 8), ImVec2(c.x, c.y + 24), IM_COL32(220, 30, 30, 255), 2.0f);
  }
  const auto& live = app.liveStroke();
  if (live.size() >= 2) {
    std::vector<ImVec2> pts;
    for (const auto& p : live) pts.push_back(pt(p));
    dl->AddPolyline(pts.data(), int(pts.size()), IM_COL32(25, 35, 90, 255), 0, 2.5f);
  }
}

void dialogs(StudioApp& app) {
  if (app.recoveryOffered() && !ImGui::IsPopupOpen("Recover unsaved work?")) ImGui::OpenPopup("Recover unsaved work?");
  if (ImGui::BeginPopupModal("Recover unsaved work?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted("Cutaway Studio did not close cleanly last time.\nRecover the work that was not saved?");
    if (ImGui::Button("Recover", ImVec2(120, 0))) {
      app.recover();
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Discard", ImVec2(120, 0))) {
      app.discardRecovery();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  if (app.pendingAction() && !app.saveAsRequested && !ImGui::IsPopupOpen("Unsaved changes")) ImGui::OpenPopup("Unsaved changes");
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    if (!app.pendingAction()) {
      ImGui::CloseCurrentPopup();
    } else {
      ImGui::Text("Save the changes to %s before you %s?", app.documentPath().empty() ? "this document" : app.documentPath().filename().string().c_str(),
                  app.pendingAction()->what.c_str());
      ImGui::TextDisabled("Enter: save, D: don't save, Esc: cancel");
      if (ImGui::Button("Save", ImVec2(110, 0))) {
        app.resolvePending(StudioApp::Answer::Save);
        ImGui::CloseCurrentPopup();
      }
      ImGui::SameLine();
      if (ImGui::Button("Don't save", ImVec2(110, 0))) {
        app.resolvePending(StudioApp::Answer::Discard);
        ImGui::CloseCurrentPopup();
      }
      ImGui::SameLine();
      if (ImGui::Button("Cancel", ImVec2(110, 0))) {
        app.resolvePending(StudioApp::Answer::Cancel);
        ImGui::CloseCurrentPopup();
      }
    }
    ImGui::EndPopup();
  }
  if (app.openRequested) {
    app.openRequested = false;
    openDialog(app);
  }
  if (app.saveAsRequested) {
    app.saveAsRequested = false;
    saveAsDialog(app);
  }
  // A job shows on the status line at once, and in this box once it has taken a quarter second.
  if (StudioApp::Job* job = app.job(); job && job->seconds() >= 0.25) {
    if (!ImGui::IsPopupOpen("Working")) ImGui::OpenPopup("Working");
    if (ImGui::BeginPopupModal("Working", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      ImGui::TextUnformatted(job->label.c_str());
      // Operations that report progress show a bar; the others how long they have run.
      const float fraction = float(job->fraction.load());
      char elapsed[32];
      std::snprintf(elapsed, sizeof elapsed, "%.1f s", job->seconds());
      ImGui::ProgressBar(fraction, ImVec2(300, 0), fraction > 0 ? nullptr : elapsed);
      if (ImGui::Button("Cancel")) app.cancelJob();
      ImGui::EndPopup();
    }
  } else if (!app.job() && ImGui::IsPopupOpen("Working")) {
    if (ImGui::BeginPopupModal("Working")) {
      ImGui::CloseCurrentPopup();
      ImGui::EndPopup();
    }
  }
  if (!app.errorMessage().empty() && !ImGui::IsPopupOpen("Message")) ImGui::OpenPopup("Message");
  if (const auto mark = app.errorMark()) {
    // Beside the place the message is about, not over it (overlays() marks it above the dimming).
    const ImVec2 size = ImGui::GetIO().DisplaySize, scale = ImGui::GetIO().DisplayFramebufferScale;
    const bool left = mark->x() / scale.x < size.x * 0.5f;
    ImGui::SetNextWindowPos(ImVec2(size.x * (left ? 0.72f : 0.28f), size.y * 0.5f), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  }
  if (ImGui::BeginPopupModal("Message", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    if (app.errorMessage().empty()) ImGui::CloseCurrentPopup();  // answered by a key
    ImGui::PushTextWrapPos(520);
    ImGui::TextUnformatted(app.errorMessage().c_str());
    ImGui::PopTextWrapPos();
    if (ImGui::Button("OK", ImVec2(120, 0))) {
      app.clearError();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

void help(StudioApp& app) {
  if (!app.showHelp) return;
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(size.x * 0.5f, size.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::Begin("Shortcuts (F1)", &app.showHelp, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
  if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_SizingFixedFit)) {
    for (const auto& [k, what] : shortcutList()) {
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(k);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(what);
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

}  // namespace

const std::vector<std::pair<const char*, const char*>>& shortcutList() {
  static const std::vector<std::pair<const char*, const char*>> list = {
      {"Left drag", "draw a stroke (or drag a handle of the cut explorer)"},
      {"Right drag", "turn the view (turntable about +y; View menu: trackball)"},
      {"Middle drag", "pan"},
      {"Wheel", "zoom"},
      {"C", "Create: inflate the closed contours"},
      {"E", "Extrusion/Sweep: rotate the contours edge-on for the second stroke"},
      {"R", "Reactivate the deactivated parts"},
      {"P / Enter", "cut explorer: add a plane / apply the cut"},
      {"K / V / Shift+stroke", "Section tool: split again / voxelize imported meshes / sweep an open stroke straight"},
      {"B / P / G / E / M", "Paint tool: brush / pencil / fill a region / erase a particle / multiply the particles into 3D"},
      {"Click / drag / Shift+click / C", "Deform tool: place an anchor / drag one / remove one / clear them"},
      {"Lasso / A / Backspace", "Copy-paste tool: lasso the part to copy / the whole region / back from the item view to the scene"},
      {"N / H / Enter / Shift+stroke", "Copy-paste tool: no repetition / new handles / add the copy / straighten along the stroke"},
      {"1, 2, 3, 4, 5, 6", "Sketch tool, Cut explorer, Section tool, Paint tool, Deform tool, Copy-paste tool"},
      {"Esc", "cancel the stroke, then the pending contours (or the work in progress)"},
      {"F", "frame the model"},
      {"Numpad 1 / 3 / 7 / 9, Home", "front / right / top / iso view (Ctrl: back / left / bottom); reset the view"},
      {"T / L", "toon shading / silhouettes on or off"},
      {"Alt+Z", "X-ray: see through the surfaces (cavities, inner structures)"},
      {"Ctrl+Z, Ctrl+Shift+Z", "undo, redo (Ctrl+Y too)"},
      {"Ctrl+N / Ctrl+O", "new document / open (documents and meshes; or drop files on the window)"},
      {"Ctrl+S / Ctrl+Shift+S", "save / save as"},
      {"Ctrl+I / Ctrl+E", "import a mesh or label map / export obj, ply, stl, glb, nrrd or vdb"},
      {"F12", "screenshot to PNG"},
      {"F1", "this list"},
      {"Ctrl+Q", "quit"},
  };
  return list;
}

bool handleKey(StudioApp& app, UiState& ui, int key, int mods) {
  const bool ctrl = mods & GLFW_MOD_CONTROL, shift = mods & GLFW_MOD_SHIFT, alt = mods & GLFW_MOD_ALT;
  // Answers to the open dialogs first.
  if (!app.errorMessage().empty()) {
    if (key == GLFW_KEY_ENTER || key == GLFW_KEY_ESCAPE || key == GLFW_KEY_KP_ENTER) app.clearError();
    return true;
  }
  if (app.pendingAction() && !app.saveAsRequested && !fileDialogOpen()) {
    if (key == GLFW_KEY_ENTER || key == GLFW_KEY_KP_ENTER) app.resolvePending(StudioApp::Answer::Save);
    else if (key == GLFW_KEY_D || key == GLFW_KEY_N) app.resolvePending(StudioApp::Answer::Discard);
    else if (key == GLFW_KEY_ESCAPE) app.resolvePending(StudioApp::Answer::Cancel);
    return true;
  }
  if (app.job()) {
    if (key == GLFW_KEY_ESCAPE) app.cancelJob();
    return true;
  }
  // Text fields and the other dialogs keep their keys.
  // (io.WantTextInput alone lags a frame behind a dialog that just closed, and behind a field
  // clicked in the last frame: the active text field's id says it at once.)
  const ImGuiContext& g = *ImGui::GetCurrentContext();
  const bool editing = g.ActiveId != 0 && g.ActiveId == g.InputTextState.ID;
  const bool typing = fileDialogOpen() || editing || (ImGui::GetIO().WantTextInput && ImGui::IsAnyItemActive());
  if (typing || ImGui::GetTopMostPopupModal()) {
    if (app.settings().trace) std::fprintf(stderr, "key %d left to the dialog or text field\n", key);
    return false;
  }
  // An open menu closes on any key; Esc only closes it, other shortcuts go on to work.
  const bool modifier = key == GLFW_KEY_LEFT_SHIFT || key == GLFW_KEY_RIGHT_SHIFT || key == GLFW_KEY_LEFT_CONTROL || key == GLFW_KEY_RIGHT_CONTROL ||
                        key == GLFW_KEY_LEFT_ALT || key == GLFW_KEY_RIGHT_ALT || key == GLFW_KEY_LEFT_SUPER || key == GLFW_KEY_RIGHT_SUPER;
  if (!modifier && ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId)) {
    ui.closeMenus = true;
    if (key == GLFW_KEY_ESCAPE) return true;
  }
  if (const auto preset = keypadPreset(key, ctrl)) {
    app.showPreset(*preset);
    return true;
  }
  if (key == GLFW_KEY_HOME) {
    app.resetView();
    return true;
  }
  if (alt && key == GLFW_KEY_Z) {
    app.command("xray");
    return true;
  }
  if (ctrl) {
    switch (key) {
      case GLFW_KEY_Z: shift ? app.redo() : app.undo(); return true;
      case GLFW_KEY_Y: app.redo(); return true;
      case GLFW_KEY_N: app.requestNew(); return true;
      case GLFW_KEY_O: app.requestOpenChooser(); return true;
      case GLFW_KEY_S: shift ? saveAsDialog(app) : (void)app.save(); return true;
      case GLFW_KEY_I: importDialog(app); return true;
      case GLFW_KEY_E: exportDialog(app); return true;
      case GLFW_KEY_Q: app.requestQuit(); return true;
      default: return false;
    }
  }
  switch (key) {
    case GLFW_KEY_ESCAPE: app.cancel(); return true;
    case GLFW_KEY_F: app.frame(); return true;
    case GLFW_KEY_F1: app.showHelp = !app.showHelp; return true;
    case GLFW_KEY_F12: screenshotDialog(ui); return true;
    case GLFW_KEY_T: app.toon = !app.toon; return true;
    case GLFW_KEY_L: app.silhouettes = !app.silhouettes; return true;
    default: break;
  }
  // The tool's commands with this key as their shortcut.
  if (const std::string name = keyName(key); !name.empty()) {
    const CommandTable commands = app.tool().commands(app);
    if (const Command* c = findShortcut(commands, name)) {
      app.command(c->name);
      return true;
    }
  }
  if (key >= GLFW_KEY_1 && key <= GLFW_KEY_9 && std::size_t(key - GLFW_KEY_1) < app.tools().size()) {
    app.setTool(std::size_t(key - GLFW_KEY_1));
    return true;
  }
  return false;
}

void drawUi(StudioApp& app, UiState& ui) {
  if (ui.closeMenus) {
    ImGui::ClosePopupsExceptModals();
    ui.closeMenus = false;
  }
  menuBar(app, ui);
  toolbar(app);
  historyPanel(app, regionsPanel(app));
  statusLine(app, ui);
  overlays(app);
  help(app);
  dialogs(app);
  drawFileDialog();
}

}  // namespace cutaway::studio
