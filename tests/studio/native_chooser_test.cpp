// The desktop's own file chooser (#17 item 4): the command lines asked of zenity and kdialog,
// the child process's outcomes, and the file dialog's flow with it, using stand-in choosers
// (shell scripts named zenity on a test PATH) since neither program is installed on CI.

#include "native_chooser.h"

#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "file_dialog.h"
#include "fixtures/mesh_fixtures.h"

namespace cutaway::studio {
namespace {

namespace fs = std::filesystem;

// A stand-in chooser: a shell script `name` in dir running `body`.
void script(const fs::path& dir, const std::string& name, const std::string& body) {
  const fs::path p = dir / name;
  std::ofstream(p) << "#!/bin/sh\n" << body << "\n";
  fs::permissions(p, fs::perms::owner_all);
}

// Sets an environment variable for one test and puts the old value back.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : mName(name) {
    if (const char* old = std::getenv(name)) mOld = old;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (mOld) setenv(mName, mOld->c_str(), 1);
    else unsetenv(mName);
  }

 private:
  const char* mName;
  std::optional<std::string> mOld;
};

ChooserProcess::Outcome waitFor(ChooserProcess& p) {
  for (int i = 0; i < 500; ++i) {
    const auto o = p.poll();
    if (o != ChooserProcess::Outcome::Running) return o;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return ChooserProcess::Outcome::Running;
}

// Frames of Dear ImGui without a window (the dialog draws into nothing).
class HeadlessImGui {
 public:
  HeadlessImGui() {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(1280, 800);
    io.IniFilename = nullptr;
    unsigned char* pixels;
    int w, h;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  }
  ~HeadlessImGui() { ImGui::DestroyContext(); }
  bool frame() {
    ImGui::GetIO().DeltaTime = 1.0f / 60;
    ImGui::NewFrame();
    const bool open = drawFileDialog();
    ImGui::Render();
    return open;
  }
};

TEST(NativeChooser, ZenityIsAskedForTheTitleTheFilterAndForASaveTheNameAndConfirmation) {
  const FileRequest open{"Open a document", {".json", ".obj"}, false, "", {}};
  EXPECT_EQ(chooserCommand(ChooserKind::Zenity, open, "/data"),
            (std::vector<std::string>{"zenity", "--file-selection", "--title=Open a document", "--filename=/data/",
                                      "--file-filter=*.json *.JSON *.obj *.OBJ | *.json *.JSON *.obj *.OBJ", "--file-filter=All files | *"}));
  const FileRequest save{"Save the document as", {".json"}, true, "hollow.json", {}};
  const auto s = chooserCommand(ChooserKind::Zenity, save, "/data");
  EXPECT_EQ(s[3], "--filename=/data/hollow.json");
  EXPECT_NE(std::find(s.begin(), s.end(), "--save"), s.end());
  EXPECT_NE(std::find(s.begin(), s.end(), "--confirm-overwrite"), s.end());
  EXPECT_EQ(chooserCommand(ChooserKind::Kdialog, save, "/data"),
            (std::vector<std::string>{"kdialog", "--title", "Save the document as", "--getsavefilename", "/data/hollow.json",
                                      "*.json *.JSON|Save the document as\n*|All files"}));
}

TEST(NativeChooser, TheEnvironmentPicksTheChooserAndWithoutADisplayItIsStudiosOwn) {
  {
    ScopedEnv pick("CUTAWAY_FILE_CHOOSER", "kdialog");
    EXPECT_EQ(chooserKind(), ChooserKind::Kdialog);
  }
  {
    ScopedEnv pick("CUTAWAY_FILE_CHOOSER", "no-such-chooser");
    EXPECT_EQ(chooserKind(), ChooserKind::Builtin);
  }
  fixtures::TempDir dir;
  script(dir.path(), "zenity", "exit 0");
  ScopedEnv path("PATH", dir.path().string());
  unsetenv("CUTAWAY_FILE_CHOOSER");
  {
    ScopedEnv display("DISPLAY", ":99");
    EXPECT_EQ(chooserKind(), ChooserKind::Zenity) << "zenity on the PATH, a display";
  }
  ScopedEnv noDisplay("DISPLAY", "");
  ScopedEnv noWayland("WAYLAND_DISPLAY", "");
  EXPECT_EQ(chooserKind(), ChooserKind::Builtin) << "no display: no desktop chooser";
}

TEST(NativeChooser, TheProcessSaysChosenCancelledOrFailedAndCanBeStopped) {
  fixtures::TempDir dir;
  script(dir.path(), "picks", "echo \"$@\" > \"" + (dir.path() / "args").string() + "\"; echo /home/me/peach.json");
  script(dir.path(), "closes", "exit 1");
  script(dir.path(), "breaks", "echo 'GLib-GIO-ERROR: no schema' >&2; exit 255");
  script(dir.path(), "waits", "sleep 30");
  script(dir.path(), "no-display", "echo '(zenity:1072): Gtk-WARNING **: cannot open display: :55' >&2; exit 1");
  ChooserProcess p;
  ASSERT_TRUE(p.start({(dir.path() / "picks").string(), "--title=Open", "a b"}));
  EXPECT_EQ(waitFor(p), ChooserProcess::Outcome::Chosen);
  EXPECT_EQ(p.path(), "/home/me/peach.json") << "the first line, without its newline";
  std::string args;
  std::getline(std::ifstream(dir.path() / "args"), args);
  EXPECT_EQ(args, "--title=Open a b") << "arguments passed as given, no shell in between";
  ASSERT_TRUE(p.start({(dir.path() / "closes").string()}));
  EXPECT_EQ(waitFor(p), ChooserProcess::Outcome::Cancelled);
  ASSERT_TRUE(p.start({(dir.path() / "breaks").string()}));
  EXPECT_EQ(waitFor(p), ChooserProcess::Outcome::Failed);
  EXPECT_EQ(p.problem(), "it exited with code 255");
  ASSERT_TRUE(p.start({(dir.path() / "no-display").string()}));
  EXPECT_EQ(waitFor(p), ChooserProcess::Outcome::Failed) << "GTK exits 1 without a display, as on a cancel";
  EXPECT_NE(p.problem().find("could not open the display"), std::string::npos) << p.problem();
  EXPECT_FALSE(p.start({(dir.path() / "missing").string()}));
  ASSERT_TRUE(p.start({(dir.path() / "waits").string()}));
  EXPECT_EQ(p.poll(), ChooserProcess::Outcome::Running);
  const auto t0 = std::chrono::steady_clock::now();
  p.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5)) << "Esc ends it at once";
}

TEST(NativeChooser, TheFileDialogTakesTheDesktopsChoiceAndFallsBackToItsOwnWhenItFails) {
  fixtures::TempDir dir;
  ScopedEnv pick("CUTAWAY_FILE_CHOOSER", "zenity");
  ScopedEnv path("PATH", dir.path().string() + ":/usr/bin:/bin");
  HeadlessImGui imgui;
  auto run = [&](const std::string& body, std::optional<fs::path>& chosen) {
    script(dir.path(), "zenity", body);
    chosen.reset();
    requestFile({"Open a document", {".json"}, false, "", [&chosen](const fs::path& p) { chosen = p; }});
    EXPECT_TRUE(fileDialogOpen());
    int frames = 0;
    bool open = true;
    for (; frames < 300 && open && !chosen; ++frames) {
      open = imgui.frame();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (open && frames > 150) break;  // still open: the fallback dialog is up
    }
    return open;
  };
  std::optional<fs::path> chosen;
  EXPECT_FALSE(run("echo /fruit/peach.json", chosen));
  EXPECT_EQ(chosen, fs::path("/fruit/peach.json")) << "the desktop's choice is the dialog's";
  EXPECT_FALSE(run("exit 1", chosen));
  EXPECT_FALSE(chosen) << "cancelled in the desktop's chooser: nothing chosen, the dialog closed";
  EXPECT_TRUE(run("exit 3", chosen)) << "a chooser that fails leaves Studio's own dialog open";
  EXPECT_FALSE(chosen);
}

}  // namespace
}  // namespace cutaway::studio
