#include "file_dialog.h"

#include <imgui.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <optional>

#include "cutaway/io/atomic_file.h"
#include "native_chooser.h"

namespace cutaway::studio {

namespace fs = std::filesystem;

namespace {

struct DialogState {
  FileRequest request;
  fs::path dir;
  char name[512] = {};
  bool justOpened = true;
  bool focusName = true;
  std::string problem;
  std::unique_ptr<ChooserProcess> native;  // the desktop's chooser, while it is open
  std::string nativeName;
};

std::optional<DialogState>& state() {
  static std::optional<DialogState> s;
  return s;
}

bool shown(const fs::directory_entry& e, const std::vector<std::string>& exts) {
  if (exts.empty()) return true;
  return std::find(exts.begin(), exts.end(), io::lowerExtension(e.path())) != exts.end();
}

int completeCallback(ImGuiInputTextCallbackData* data) {
  const DialogState& s = *state();
  const std::string done = completePath(s.dir, std::string(data->Buf, std::size_t(data->BufTextLen)), s.request.extensions);
  if (done.size() != std::size_t(data->BufTextLen)) {
    data->DeleteChars(0, data->BufTextLen);
    data->InsertChars(0, done.c_str());
  }
  return 0;
}

}  // namespace

std::string completePath(const fs::path& dir, const std::string& typed, const std::vector<std::string>& extensions) {
  const std::size_t slash = typed.find_last_of('/');
  const std::string head = slash == std::string::npos ? std::string() : typed.substr(0, slash + 1);
  const std::string stem = slash == std::string::npos ? typed : typed.substr(slash + 1);
  const fs::path where = head.empty() ? dir : (fs::path(head).is_absolute() ? fs::path(head) : dir / head);
  std::vector<std::string> names;  // matching entries, folders with their "/"
  std::error_code ec;
  for (fs::directory_iterator it(where, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (!n.starts_with(stem) || (n.starts_with(".") && !stem.starts_with("."))) continue;
    std::error_code e2;
    if (it->is_directory(e2)) names.push_back(n + "/");
    else if (shown(*it, extensions)) names.push_back(n);
  }
  if (names.empty()) return typed;
  std::string common = names.front();
  for (const std::string& n : names) {
    std::size_t k = 0;
    while (k < common.size() && k < n.size() && common[k] == n[k]) ++k;
    common.resize(k);
  }
  return common.size() > stem.size() ? head + common : typed;
}

void requestFile(FileRequest request) {
  DialogState s;
  s.dir = fs::current_path();
  std::snprintf(s.name, sizeof(s.name), "%s", request.defaultName.c_str());
  s.request = std::move(request);
  const ChooserKind kind = chooserKind();
  if (kind != ChooserKind::Builtin) {
    s.nativeName = chooserName(kind);
    auto process = std::make_unique<ChooserProcess>();
    if (process->start(chooserCommand(kind, s.request, s.dir))) s.native = std::move(process);
    else s.problem = "The desktop's file chooser (" + s.nativeName + ") did not start; choose here instead.";
  }
  state() = std::move(s);
}

namespace {

// While the desktop's chooser is open: a note over the dimmed window, Esc or Cancel ends it.
// Returns the chosen path, or sets `open` false when it was cancelled; falls back to the
// dialog below (with the reason) when it failed.
std::optional<fs::path> pollNative(DialogState& s, bool& open) {
  switch (s.native->poll()) {
    case ChooserProcess::Outcome::Chosen: return s.native->path();
    case ChooserProcess::Outcome::Cancelled: open = false; return std::nullopt;
    case ChooserProcess::Outcome::Failed:
      s.problem = "The desktop's file chooser (" + s.nativeName + ") failed: " + s.native->problem() + "; choose here instead.";
      s.native.reset();
      s.justOpened = true;
      return std::nullopt;
    case ChooserProcess::Outcome::Running: break;
  }
  const char* id = "Choosing a file##cutaway-native-chooser";
  if (!ImGui::IsPopupOpen(id)) ImGui::OpenPopup(id);
  if (ImGui::BeginPopupModal(id, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s", s.request.title.c_str());
    ImGui::TextDisabled("Choose in the desktop's file chooser (%s) window.", s.nativeName.c_str());
    if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
      s.native->stop();
      open = false;
    }
    if (!open) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  return std::nullopt;
}

}  // namespace

bool fileDialogOpen() { return state().has_value(); }

bool drawFileDialog() {
  auto& st = state();
  if (!st) return false;
  DialogState& s = *st;
  if (s.native) {
    bool open = true;
    const std::optional<fs::path> chosen = pollNative(s, open);
    if (chosen || !open) {
      FileRequest req = std::move(s.request);
      st.reset();
      if (chosen && req.chosen) req.chosen(*chosen);
      return st.has_value();
    }
    if (s.native) return true;
  }
  const char* id = "Choose a file##cutaway-file-dialog";
  if (s.justOpened) {
    ImGui::OpenPopup(id);
    s.justOpened = false;
  }
  ImGui::SetNextWindowSize(ImVec2(620, 440), ImGuiCond_Appearing);
  bool open = true;
  std::optional<fs::path> chosen;
  ImVec4 bg = ImGui::GetStyleColorVec4(ImGuiCol_PopupBg);
  bg.w = 1.0f;  // opaque: the model does not show through the list
  ImGui::PushStyleColor(ImGuiCol_PopupBg, bg);
  const bool shownNow = ImGui::BeginPopupModal(id, &open);
  ImGui::PopStyleColor();
  if (shownNow) {
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) open = false;
    ImGui::TextUnformatted(s.request.title.c_str());
    ImGui::TextDisabled("%s", s.dir.string().c_str());
    if (ImGui::Button("Up") && s.dir.has_parent_path()) s.dir = s.dir.parent_path();
    ImGui::BeginChild("files", ImVec2(0, -64), true);
    std::vector<fs::directory_entry> dirs, files;
    std::error_code ec;
    for (fs::directory_iterator it(s.dir, ec), end; !ec && it != end; it.increment(ec)) {
      if (it->path().filename().string().starts_with(".")) continue;
      std::error_code e2;
      if (it->is_directory(e2)) dirs.push_back(*it);
      else if (shown(*it, s.request.extensions)) files.push_back(*it);
    }
    auto byName = [](const fs::directory_entry& a, const fs::directory_entry& b) { return a.path().filename() < b.path().filename(); };
    std::sort(dirs.begin(), dirs.end(), byName);
    std::sort(files.begin(), files.end(), byName);
    for (const auto& d : dirs)
      if (ImGui::Selectable(("[dir] " + d.path().filename().string()).c_str(), false, ImGuiSelectableFlags_AllowDoubleClick) &&
          ImGui::IsMouseDoubleClicked(0))
        s.dir = d.path();
    for (const auto& f : files) {
      const std::string n = f.path().filename().string();
      if (ImGui::Selectable(n.c_str(), n == s.name, ImGuiSelectableFlags_AllowDoubleClick)) {
        std::snprintf(s.name, sizeof(s.name), "%s", n.c_str());
        if (ImGui::IsMouseDoubleClicked(0)) chosen = f.path();
      }
    }
    ImGui::EndChild();
    ImGui::SetNextItemWidth(-150);
    if (s.focusName) {
      ImGui::SetKeyboardFocusHere();  // type a name (or a whole path) at once
      s.focusName = false;
    }
    ImGui::PushStyleVar(ImGuiStyleVar_FrameBorderSize, 1.0f);  // the field shows even when empty
    const bool enter = ImGui::InputTextWithHint("##name", "file name or path (Tab completes)", s.name, sizeof(s.name),
                                                ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_CallbackCompletion, completeCallback);
    ImGui::PopStyleVar();
    ImGui::SameLine();
    if ((ImGui::Button(s.request.save ? "Save" : "Open") || enter) && std::strlen(s.name) > 0) {
      fs::path p = fs::path(s.name).is_absolute() ? fs::path(s.name) : s.dir / s.name;
      if (!s.request.save && !fs::exists(p, ec)) {
        s.problem = "No such file: " + p.string();
        s.focusName = true;  // type the name again at once
      } else if (fs::is_directory(p, ec)) {
        s.dir = p;  // a folder typed or completed: look inside it
        s.name[0] = 0;
        s.focusName = true;
      } else {
        chosen = p;
      }
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) open = false;
    if (!s.problem.empty()) ImGui::TextColored(ImVec4(0.8f, 0.2f, 0.2f, 1), "%s", s.problem.c_str());
    if (chosen || !open) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  } else {
    open = false;
  }
  if (chosen || !open) {
    FileRequest req = std::move(s.request);
    st.reset();
    if (chosen && req.chosen) req.chosen(*chosen);
  }
  return st.has_value();
}

}  // namespace cutaway::studio
