#include "control_panel.h"

#include <cstdio>

#include <imgui.h>

#include <algorithm>
#include <variant>

#include "file_dialog.h"

namespace cutaway::studio {

namespace {

// One overload per ToolControl kind; `label` is the ImGui label (unique inside the pushed ID).
struct Draw {
  const ToolControl& c;
  const char* label = c.label.c_str();

  void operator()(const ToolControl::Text&) const { ImGui::TextUnformatted(label); }
  void operator()(const ToolControl::Separator&) const { ImGui::Separator(); }
  // The label on its own line above a full-width widget: the toolbar is too narrow for a label
  // beside a slider or a list (it was cut off).
  const char* labelAbove() const {
    if (c.label.empty()) return "##value";
    ImGui::TextUnformatted(label);
    ImGui::SetNextItemWidth(-1);
    return "##value";
  }
  void operator()(const ToolControl::IntSlider& s) const {
    int v = s.get();
    if (ImGui::SliderInt(labelAbove(), &v, s.min, s.max, s.format.c_str())) s.set(v);
  }
  void operator()(const ToolControl::FloatSlider& s) const {
    float v = s.get();
    if (ImGui::SliderFloat(labelAbove(), &v, s.min, s.max, s.format.c_str())) s.set(v);
  }
  void operator()(const ToolControl::Checkbox& b) const {
    bool v = b.get();
    if (ImGui::Checkbox(label, &v)) b.set(v);
  }
  void operator()(const ToolControl::Radio& r) const {
    if (ImGui::RadioButton(label, r.selected())) r.select();
  }
  void operator()(const ToolControl::Choice& ch) const {
    int v = ch.get();
    const auto item = [](void* data, int i, const char** out) {
      *out = (*static_cast<const std::vector<std::string>*>(data))[std::size_t(i)].c_str();
      return true;
    };
    if (ImGui::Combo(labelAbove(), &v, item, const_cast<std::vector<std::string>*>(&ch.options), int(ch.options.size()))) ch.set(v);
  }
  void operator()(const ToolControl::ColorEdit& e) const {
    const Color c0 = e.get();
    if (e.onRelease) {
      Color picked;
      if (colorEditOnRelease(label, c0, picked)) e.set(picked);
      return;
    }
    float rgb[3] = {c0.r, c0.g, c0.b};
    if (ImGui::ColorEdit3(label, rgb, ImGuiColorEditFlags_NoInputs)) e.set(Color{rgb[0], rgb[1], rgb[2], c0.a});
  }
  void operator()(const ToolControl::Numbers& n) const {
    std::vector<float> v = n.get();
    v.resize(std::size_t(std::clamp(n.count, 1, 4)));
    if (ImGui::InputScalarN(labelAbove(), ImGuiDataType_Float, v.data(), int(v.size()), nullptr, nullptr, n.format.c_str(), ImGuiInputTextFlags_EnterReturnsTrue))
      n.set(v);
  }
  void operator()(const ToolControl::FilePath& f) const {
    const std::filesystem::path p = f.get();
    const std::string text = c.label + ": " + (p.empty() ? std::string("(none)") : p.filename().string());
    if (ImGui::Button(text.c_str(), ImVec2(-1, 0))) requestFile(FileRequest{f.dialogTitle, f.extensions, false, "", f.set});
  }
  void operator()(const ToolControl::Button& b) const {
    if (ImGui::Button(label)) b.press();
  }
};

}  // namespace

void drawControls(const ToolControls& controls) {
  for (std::size_t i = 0; i < controls.size(); ++i) {
    const ToolControl& c = controls[i];
    ImGui::PushID(int(i));
    std::visit(Draw{c}, c.kind);
    if (!c.tooltip.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", c.tooltip.c_str());
    ImGui::PopID();
  }
}

// The edit in progress (at most one at a time): the widget's id and its copy of the value. A
// widget that is not being edited draws a copy of its own current value, so drawing the other
// rows never touches the edit in progress.
bool colorEditOnRelease(const char* label, const Color& current, Color& out) {
  static ImGuiID editing = 0;
  static float edit[3];
  const ImGuiID id = ImGui::GetID(label);
  float mine[3] = {current.r, current.g, current.b};
  float* value = editing == id ? edit : mine;
  // No drag and drop onto the swatch: a dropped color changes it without an edit to end.
  if (ImGui::ColorEdit3(label, value, ImGuiColorEditFlags_NoInputs | ImGuiColorEditFlags_NoDragDrop) && editing != id) {
    std::copy(mine, mine + 3, edit);
    editing = id;
  }
  if (!(ImGui::IsItemDeactivatedAfterEdit() && editing == id)) return false;
  editing = 0;
  out = Color{edit[0], edit[1], edit[2], current.a};
  return true;
}

bool textEditOnRelease(const char* label, const std::string& current, std::string& out) {
  static ImGuiID editing = 0;
  static char edit[128];
  const ImGuiID id = ImGui::GetID(label);
  char mine[sizeof edit];
  std::snprintf(mine, sizeof mine, "%s", current.c_str());
  char* value = editing == id ? edit : mine;
  // A click selects the whole name, so typing replaces it.
  if (ImGui::InputText(label, value, sizeof edit, ImGuiInputTextFlags_AutoSelectAll) && editing != id) {
    std::copy(mine, mine + sizeof mine, edit);
    editing = id;
  }
  // Esc: InputText puts the old text back, so the edit ends unchanged.
  if (!(ImGui::IsItemDeactivatedAfterEdit() && editing == id)) return false;
  editing = 0;
  out = edit;
  return out != current;
}

}  // namespace cutaway::studio
