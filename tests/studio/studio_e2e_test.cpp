// End to end: cutaway-studio in a real window under Xvfb, driven by xdotool as a person would
// (mouse strokes, keys, the Save As dialog), checked through its screenshots (xwd), its
// autosave file and the saved Document replayed by the cutaway command.
// ctest runs this binary under xvfb-run; it skips itself when there is no display.

#include <gtest/gtest.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cutaway/geometry/primitives.h"
#include "cutaway/io/image.h"
#include "cutaway/io/mesh_io.h"
#include "fixtures/mesh_fixtures.h"
#include "fixtures/sketch_fixtures.h"

extern char** environ;

namespace cutaway {
namespace {

namespace fs = std::filesystem;

std::string run(const std::string& cmd, int* code = nullptr) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  if (code) *code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

void sleepMs(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

// The xdotool arguments of one stroke through `points` (pressed at the first, released at the last).
std::string strokeArgs(const std::vector<Vec2>& points) {
  std::ostringstream s;
  s << "mousemove " << int(points[0].x()) << " " << int(points[0].y()) << " mousedown 1";
  for (std::size_t i = 1; i < points.size(); ++i) s << " mousemove " << std::lround(points[i].x()) << " " << std::lround(points[i].y());
  s << " mouseup 1";
  return s.str();
}
std::vector<Vec2> circle(double cx, double cy, double r) { return fixtures::circlePoints(cx, cy, r, 48); }
std::vector<Vec2> polyline(const std::vector<Vec2>& corners) { return fixtures::polylinePoints(corners); }

// Reads an X window dump (xwd -root), 24/32-bit TrueColor, into RGBA.
io::Image readXwd(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> d((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto u32 = [&](std::size_t i) { return (std::uint32_t(d[4 * i]) << 24) | (std::uint32_t(d[4 * i + 1]) << 16) | (std::uint32_t(d[4 * i + 2]) << 8) | d[4 * i + 3]; };
  if (d.size() < 100) return io::Image(1, 1);
  const std::uint32_t headerSize = u32(0), width = u32(4), height = u32(5), byteOrder = u32(7), bpp = u32(11), bytesPerLine = u32(12);
  const std::uint32_t redMask = u32(14), greenMask = u32(15), blueMask = u32(16), ncolors = u32(19);
  io::Image img{int(width), int(height)};
  const std::size_t start = headerSize + std::size_t(ncolors) * 12;
  if (bpp != 32 || d.size() < start + std::size_t(bytesPerLine) * height) return io::Image(1, 1);
  auto channel = [](std::uint32_t px, std::uint32_t mask) {
    int shift = 0;
    while (mask && !(mask & 1)) mask >>= 1, ++shift;
    return std::uint8_t(((px >> shift) & mask) * 255 / std::max<std::uint32_t>(mask, 1));
  };
  for (std::uint32_t y = 0; y < height; ++y)
    for (std::uint32_t x = 0; x < width; ++x) {
      const unsigned char* p = &d[start + std::size_t(y) * bytesPerLine + 4 * x];
      const std::uint32_t px = byteOrder == 0 ? (p[0] | (p[1] << 8) | (p[2] << 16) | (std::uint32_t(p[3]) << 24))
                                              : ((std::uint32_t(p[0]) << 24) | (p[1] << 16) | (p[2] << 8) | p[3]);
      unsigned char* o = &img.rgba[(std::size_t(y) * width + x) * 4];
      o[0] = channel(px, redMask), o[1] = channel(px, greenMask), o[2] = channel(px, blueMask), o[3] = 255;
    }
  return img;
}

struct Pixel {
  int r, g, b;
  int luma() const { return (r * 3 + g * 6 + b) / 10; }
  int saturation() const { return std::max({r, g, b}) - std::min({r, g, b}); }
};
Pixel at(const io::Image& img, int x, int y) {
  const unsigned char* p = &img.rgba[(std::size_t(y) * img.width + x) * 4];
  return {p[0], p[1], p[2]};
}
// The 3D view between the toolbar (left), the regions panel (right) and the status line.
constexpr int kX0 = 220, kX1 = 1020, kY0 = 30, kY1 = 760;

// Pixels of the model: the background gradient is grey-blue, the model's colors are not.
int modelPixels(const io::Image& img) {
  int n = 0;
  for (int y = kY0; y < kY1; ++y)
    for (int x = kX0; x < kX1; ++x) n += at(img, x, y).saturation() > 45;
  return n;
}
// The mean luma of the rectangle [x0, x1) x [y0, y1).
double meanLuma(const io::Image& img, int x0, int y0, int x1, int y1) {
  double sum = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) sum += at(img, x, y).luma();
  return sum / double((x1 - x0) * (y1 - y0));
}
// Pixels of the rectangle [x0, x1) x [y0, y1) whose color differs by more than 30 in a channel.
int changedPixels(const io::Image& a, const io::Image& b, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const Pixel p = at(a, x, y), q = at(b, x, y);
      n += std::max({std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b)}) > 30;
    }
  return n;
}
// Dark line pixels with background on both sides: broken silhouettes of hidden parts (the model's
// own silhouettes have the model on one side).
int ghostLinePixels(const io::Image& img) {
  auto background = [&](int x, int y) { const Pixel p = at(img, x, y); return p.saturation() < 40 && p.luma() > 150; };
  int n = 0;
  for (int y = kY0 + 4; y < kY1 - 4; ++y)
    for (int x = kX0 + 4; x < kX1 - 4; ++x) {
      if (at(img, x, y).luma() > 110) continue;
      if ((background(x - 4, y) && background(x + 4, y)) || (background(x, y - 4) && background(x, y + 4))) ++n;
    }
  return n;
}

class Studio {
 public:
  Studio(const fs::path& home, const std::vector<std::string>& args) : mHome(home) {
    std::vector<std::string> argv{CUTAWAY_STUDIO_PATH, "--home", home.string(), "--size", "1280x800"};
    // Studio's own file dialog, which xdotool drives here, even where zenity or kdialog is
    // installed (native_chooser.h).
    setenv("CUTAWAY_FILE_CHOOSER", "builtin", 1);
    // Sanitizer builds run unoptimized: a coarser sketch volume keeps them within the timeouts.
    if (const char* r = std::getenv("CUTAWAY_E2E_RESOLUTION")) argv.insert(argv.end(), {"--resolution", r});
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> cargv;
    for (auto& a : argv) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    const std::string log = (home / "studio.log").string();
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    if (posix_spawn(&mPid, cargv[0], &fa, nullptr, cargv.data(), environ) != 0) mPid = -1;
    posix_spawn_file_actions_destroy(&fa);
    int code = 0;
    run("timeout 60 xdotool search --sync --name 'Cutaway Studio'", &code);
    mStarted = mPid > 0 && code == 0;
    sleepMs(1500);
  }
  ~Studio() {
    if (mPid > 0 && !mExited) {
      kill(mPid, SIGKILL);
      waitpid(mPid, nullptr, 0);
    }
  }
  bool started() const { return mStarted; }
  void xdo(const std::string& args) { run("xdotool " + args); }
  void stroke(const std::vector<Vec2>& points) {
    // Move there first, as a hand does: the window learns that the pointer left the toolbar.
    xdo("mousemove " + std::to_string(int(points[0].x())) + " " + std::to_string(int(points[0].y())));
    sleepMs(300);
    xdo(strokeArgs(points));
    sleepMs(300);
  }
  void key(const std::string& k) {
    xdo("key " + k);
    sleepMs(300);
  }
  io::Image screenshot(const std::string& name) {
    const fs::path p = mHome / (name + ".xwd");
    run("xwd -root -silent > '" + p.string() + "'");
    io::Image img = readXwd(p);
    if (const char* dir = std::getenv("CUTAWAY_SCREENSHOT_DIR")) {
      std::ofstream(fs::path(dir) / (name + ".png"), std::ios::binary) << io::encodePng(img);
    }
    return img;
  }
  /// Whether the autosave (written after every change) holds `n` operations now.
  bool hasOperations(std::size_t n) {
    try {
      std::ifstream in(mHome / "recovery.json");
      return in && nlohmann::json::parse(in).at("operations").size() == n;
    } catch (const std::exception&) {
      return false;
    }
  }
  /// Waits until the autosave (written after every change) holds `n` operations.
  bool waitForOperations(std::size_t n, int timeoutMs = 60000) {
    for (int t = 0; t < timeoutMs; t += 200) {
      try {
        std::ifstream in(mHome / "recovery.json");
        if (in) {
          const auto j = nlohmann::json::parse(in);
          if (j.at("operations").size() == n) {
            sleepMs(1200);  // let the automatic rotation (0.5 s) finish and a frame be drawn
            return true;
          }
        }
      } catch (const std::exception&) {
      }
      sleepMs(200);
    }
    return false;
  }
  /// Answers the file dialog that `shortcut` opens with `path` (typed over the suggested name)
  /// and waits up to 5 s for the file to appear; returns whether it did.
  bool chooseFile(const std::string& shortcut, const fs::path& path) {
    key(shortcut);
    sleepMs(1000);  // the dialog opens and takes the keys a frame or two later (300 ms a frame)
    key("ctrl+a");
    xdo("type --delay 20 '" + path.string() + "'");
    key("Return");
    for (int i = 0; i < 50 && !fs::exists(path); ++i) sleepMs(100);
    if (!fs::exists(path)) screenshot("studio-choose-failed");  // what the window showed instead
    return fs::exists(path);
  }
  /// Waits until the window title is `title` (Studio sets it after the frame that changed it).
  bool waitForTitle(const std::string& title, int timeoutMs = 60000) {
    for (int t = 0; t < timeoutMs; t += 100) {
      std::string name = run("xdotool search --name 'Cutaway Studio' getwindowname");
      while (!name.empty() && (name.back() == '\n' || name.back() == '\r')) name.pop_back();
      if (name == title) return true;
      sleepMs(100);
    }
    return false;
  }
  /// Waits for the process to end; returns its exit code, or -1 on timeout.
  int waitForExit(int timeoutMs = 30000) {
    for (int t = 0; t < timeoutMs; t += 100) {
      int status = 0;
      if (waitpid(mPid, &status, WNOHANG) == mPid) {
        mExited = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      sleepMs(100);
    }
    return -1;
  }

 private:
  fs::path mHome;
  pid_t mPid = -1;
  bool mStarted = false, mExited = false;
};

bool haveDisplay() { return std::getenv("DISPLAY") && run("xdotool getdisplaygeometry").find("1280 800") != std::string::npos; }

TEST(StudioEndToEnd, SketchCutDeactivateSaveAndReplay) {
  if (!haveDisplay()) GTEST_SKIP() << "needs a 1280x800 X display (ctest runs this under xvfb-run)";
  fixtures::TempDir home;
  Studio studio(home.path(), {});
  ASSERT_TRUE(studio.started()) << run("cat '" + (home / "studio.log").string() + "'");
  const io::Image empty = studio.screenshot("studio-empty");
  EXPECT_LT(modelPixels(empty), 100);

  // A circle drawn 40 px past its start and backing up at the end, as hands close them, and
  // Create (the toolbar button, clicked as a person would).
  std::vector<Vec2> overshot;
  const std::vector<Vec2> hand = fixtures::handDrawnCircle(150, 40, 6, 12, 640, 400);
  for (std::size_t i = 0; i < hand.size(); i += 3) overshot.push_back(hand[i]);
  overshot.push_back(hand.back());
  studio.stroke(overshot);
  studio.xdo("mousemove 104 121");
  sleepMs(400);
  studio.xdo("click 1");
  ASSERT_TRUE(studio.waitForOperations(1)) << "Create did not happen";
  const io::Image sphere = studio.screenshot("studio-sphere");
  EXPECT_GT(modelPixels(sphere), 40000);

  // A nested pair of contours on the sphere, Extrusion/Sweep (key E), then the path down
  // through the body in the automatically rotated view: a tube through the sphere.
  studio.stroke(circle(640, 400, 55));
  studio.stroke(circle(640, 400, 28));
  studio.key("e");
  sleepMs(1200);
  studio.stroke(polyline({{640, 390}, {640, 730}}));
  ASSERT_TRUE(studio.waitForOperations(2)) << "the sweep did not happen";
  studio.screenshot("studio-sweep");

  // A cut with a stroke (no corner) down the right side: removes what lies on its left.
  studio.stroke(polyline({{740, 80}, {740, 720}}));
  ASSERT_TRUE(studio.waitForOperations(3)) << "the cut did not happen";
  const io::Image cut = studio.screenshot("studio-cut");
  const int ghostBefore = ghostLinePixels(cut);

  // A stroke across the cut face ending in a corner: deactivates the side the corner turns to.
  studio.stroke(polyline({{380, 520}, {900, 520}, {900, 570}}));
  ASSERT_TRUE(studio.waitForOperations(4)) << "the deactivation did not happen";
  const io::Image deactivated = studio.screenshot("studio-deactivated");
  EXPECT_GT(modelPixels(deactivated), 5000);
  const int ghostAfter = ghostLinePixels(deactivated);
  EXPECT_GT(ghostAfter, 150) << "no broken-line silhouettes of the deactivated part";
  EXPECT_GT(ghostAfter, 4 * ghostBefore + 50);

  // Save (Ctrl+S asks for a name the first time), then quit: no prompt, recovery file gone.
  const fs::path saved = home / "saved.json";
  ASSERT_TRUE(studio.chooseFile("ctrl+s", saved)) << "Save As did not write " << saved;
  // The title names the saved file without the unsaved mark once the dialog has closed.
  EXPECT_TRUE(studio.waitForTitle("Cutaway Studio - saved.json"));
  sleepMs(500);
  studio.key("ctrl+q");
  const int exitCode = studio.waitForExit();
  if (exitCode != 0) studio.screenshot("studio-quit-failed");
  EXPECT_EQ(exitCode, 0) << run("grep -v '^stroke' '" + (home / "studio.log").string() + "' | tail -20");
  EXPECT_FALSE(fs::exists(home / "recovery.json"));

  // The saved Document replays headless to the same kind of model.
  int code = 0;
  const std::string out = run(std::string(CUTAWAY_CLI_PATH) + " info --json '" + saved.string() + "'", &code);
  ASSERT_EQ(code, 0) << out;
  const auto info = nlohmann::json::parse(out);
  std::vector<std::string> types = info.at("operation_types");
  EXPECT_EQ(info.at("operations"), 4);
  ASSERT_EQ(info.at("regions").size(), 1u);
  const auto& body = info["regions"][0];
  EXPECT_EQ(body.at("name"), "body");
  EXPECT_TRUE(body.at("surface").at("watertight").get<bool>());
  EXPECT_EQ(body.at("surface").at("genus"), 1) << "a sphere with a tube through it";
  const auto doc = nlohmann::json::parse(std::ifstream(saved));
  std::vector<std::string> ops;
  for (const auto& op : doc.at("operations")) ops.push_back(op.at("op"));
  EXPECT_EQ(ops, (std::vector<std::string>{"create", "sweep", "cut", "deactivate"}));
}

TEST(StudioEndToEnd, CutExplorerDragsThePlaneAndShowsTexturedCaps) {
  if (!haveDisplay()) GTEST_SKIP() << "needs a 1280x800 X display (ctest runs this under xvfb-run)";
  fixtures::TempDir home;
  // A mesh pair: a sphere with a smaller sphere inside; cap images of one green.
  const geometry::Mesh outer = geometry::makeUvSphere(1.0, 96, 48), inner = geometry::makeUvSphere(0.35, 48, 24);
  io::saveMesh(home / "outer.ply", {io::MeshPart{"outer", &outer}});
  io::saveMesh(home / "inner.ply", {io::MeshPart{"inner", &inner}});
  io::Image green(16, 16);
  for (std::size_t i = 0; i < green.rgba.size(); i += 4) green.rgba[i] = 40, green.rgba[i + 1] = 200, green.rgba[i + 2] = 60, green.rgba[i + 3] = 255;
  for (const char* n : {"x.png", "y.png", "z.png"}) std::ofstream(home / n, std::ios::binary) << io::encodePng(green);
  Studio studio(home.path(), {(home / "outer.ply").string(), (home / "inner.ply").string(), "--cut", "--cap-images",
                              (home / "x.png").string() + "," + (home / "y.png").string() + "," + (home / "z.png").string()});
  ASSERT_TRUE(studio.started()) << run("cat '" + (home / "studio.log").string() + "'");
  auto greenPixels = [](const io::Image& img) {
    int n = 0;
    for (int y = kY0; y < kY1; ++y)
      for (int x = kX0; x < kX1; ++x) {
        const Pixel p = at(img, x, y);
        n += p.g > p.r + 60 && p.g > p.b + 60;
      }
    return n;
  };
  const io::Image before = studio.screenshot("studio-explorer-before");
  const int capBefore = greenPixels(before);
  EXPECT_GT(capBefore, 2000) << "the cap is not drawn in the cap images' color";
  // Drag the plane's round handle (at the model's center, the middle of the window) to the
  // right: the plane moves along its normal and less is cut away.
  studio.xdo("mousemove 640 400 mousedown 1 mousemove 660 400 mousemove 690 400 mousemove 720 400 mousemove 740 400 mouseup 1");
  sleepMs(2000);
  const io::Image after = studio.screenshot("studio-explorer-dragged");
  const int capAfter = greenPixels(after);
  EXPECT_GT(capAfter, 2000);
  EXPECT_GT(std::abs(capAfter - capBefore), 300) << "dragging the handle did not move the cap";
  // Quitting with unsaved changes (the imports) asks first; D answers "Don't save".
  studio.key("ctrl+q");
  studio.key("d");
  EXPECT_EQ(studio.waitForExit(), 0);
}


// The README's walkthrough, as a new user follows it: a torus, a new document, a hollow sphere
// by loop extrusion, cut open in the cut explorer, saved, quit, reopened and exported as glb.
TEST(StudioEndToEnd, ReadmeWalkthrough) {
  if (!haveDisplay()) GTEST_SKIP() << "needs a 1280x800 X display (ctest runs this under xvfb-run)";
  fixtures::TempDir home;
  const fs::path saved = home / "hollow.json", glb = home / "hollow.glb";
  auto info = [](const fs::path& file) {
    int code = 0;
    const std::string out = run(std::string(CUTAWAY_CLI_PATH) + " info --json '" + file.string() + "'", &code);
    EXPECT_EQ(code, 0) << out;
    return code == 0 ? nlohmann::json::parse(out) : nlohmann::json::object();
  };
  {
    Studio studio(home.path(), {});
    ASSERT_TRUE(studio.started());
    // 1. A torus: a circle with a smaller one inside, then Create.
    studio.stroke(circle(640, 400, 160));
    studio.stroke(circle(640, 400, 60));
    studio.xdo("mousemove 104 121");
    sleepMs(400);
    studio.xdo("click 1");
    ASSERT_TRUE(studio.waitForOperations(1));
    studio.screenshot("studio-torus");
    EXPECT_EQ(info(home / "recovery.json").at("regions")[0].at("surface").at("genus"), 1);
    // 2. New; the unsaved torus is discarded (D).
    studio.key("ctrl+n");
    studio.key("d");
    for (int i = 0; i < 30 && fs::exists(home / "recovery.json"); ++i) sleepMs(100);
    EXPECT_FALSE(fs::exists(home / "recovery.json")) << "New did not start over";
    // 3. A sphere; a stroke down its middle ending in a hook to the right deactivates the right
    //    half and turns the exposed face to the viewer.
    studio.stroke(circle(640, 400, 150));
    studio.key("c");
    ASSERT_TRUE(studio.waitForOperations(1));
    studio.stroke(polyline({{640, 150}, {640, 650}, {690, 650}}));
    ASSERT_TRUE(studio.waitForOperations(2)) << "the deactivation did not happen";
    // 4. A contour on the face, Extrusion/Sweep, a loop around it; Reactivate: a hollow sphere.
    studio.stroke(circle(640, 400, 60));
    studio.key("e");
    sleepMs(1200);
    studio.stroke(circle(640, 400, 100));
    // The loop extrusion takes about a second: the window stays up and shows it busy (the
    // Working box dims the rest of the window once the job has run a quarter second), then the
    // result swaps in. Screenshots every ~0.2 s until it is recorded; one of them, if it ran long.
    const auto started = std::chrono::steady_clock::now();
    double dimmest = 255;
    while (!studio.hasOperations(3) && std::chrono::steady_clock::now() - started < std::chrono::seconds(60))
      dimmest = std::min(dimmest, meanLuma(studio.screenshot("studio-busy"), 1040, 300, 1270, 700));
    const double ranFor = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    ASSERT_TRUE(studio.waitForOperations(3)) << "the loop extrusion did not happen";
    const double after = meanLuma(studio.screenshot("studio-loop-done"), 1040, 300, 1270, 700);
    if (ranFor > 1.0) EXPECT_LT(dimmest + 30, after) << "no busy indicator while the loop extrusion ran (" << ranFor << " s)";
    studio.key("r");
    ASSERT_TRUE(studio.waitForOperations(4));
    const auto hollow = info(home / "recovery.json").at("regions")[0].at("surface");
    EXPECT_EQ(hollow.at("components"), 2) << "not hollow: " << hollow.dump();
    EXPECT_TRUE(hollow.at("watertight").get<bool>());
    // 4b. X-ray (Alt+Z) shows the cavity behind the face: the pixels over it change.
    sleepMs(800);  // the frame with the re-extracted surface (300 ms a frame on llvmpipe)
    const io::Image opaque = studio.screenshot("studio-hollow-opaque");
    studio.key("alt+z");
    sleepMs(800);
    const io::Image xray = studio.screenshot("studio-hollow-xray");
    EXPECT_GT(changedPixels(opaque, xray, 560, 320, 720, 480), 4000) << "X-ray shows nothing more inside";
    // A shortcut works while a menu is open, and closes it: View, then Alt+Z (X-ray off). The
    // rectangle is the part of the menu over the 3D view (the toolbar's title shows focus).
    studio.xdo("mousemove 113 10");
    sleepMs(1000);  // a frame or two (300 ms each on llvmpipe) to see the pointer over the menu
    studio.xdo("mousedown 1");
    sleepMs(150);
    studio.xdo("mouseup 1");
    sleepMs(1000);
    const io::Image menu = studio.screenshot("studio-view-menu");
    EXPECT_GT(changedPixels(opaque, menu, 215, 40, 370, 190), 300) << "the View menu did not open (its text)";
    studio.key("alt+z");
    sleepMs(800);
    const io::Image closed = studio.screenshot("studio-menu-closed");
    EXPECT_LT(changedPixels(opaque, closed, 215, 40, 370, 190), 100) << "the menu stayed open";
    EXPECT_LT(changedPixels(opaque, closed, 560, 320, 720, 480), 200) << "X-ray stayed on";
    // 5. Cut it open and look inside: the cut explorer (2), then Apply cut (Enter).
    studio.key("2");
    sleepMs(1500);
    const io::Image open = studio.screenshot("studio-hollow-cut");
    EXPECT_GT(modelPixels(open), 20000);
    studio.key("Return");
    ASSERT_TRUE(studio.waitForOperations(5)) << "Apply cut did not record the cut";
    // 6. Save with a name, typed fast (over 100 key events, 10 ms apart: several to a frame),
    //    with a slip mended by BackSpaces: every event arrives, in order. Then quit.
    studio.key("ctrl+s");
    sleepMs(1000);
    studio.key("ctrl+a");
    studio.xdo("type --delay 10 '" + saved.string() + "XYZWVU'");
    studio.xdo("key --delay 10 BackSpace BackSpace BackSpace BackSpace BackSpace BackSpace");
    studio.key("Return");
    for (int i = 0; i < 100 && !fs::exists(saved); ++i) sleepMs(100);
    ASSERT_TRUE(fs::exists(saved)) << "Save As did not write " << saved << " (keys typed fast were lost)";
    EXPECT_TRUE(studio.waitForTitle("Cutaway Studio - hollow.json"));
    sleepMs(500);
    studio.key("ctrl+q");
    EXPECT_EQ(studio.waitForExit(), 0);
  }
  const auto doc = nlohmann::json::parse(std::ifstream(saved));
  std::vector<std::string> ops;
  for (const auto& op : doc.at("operations")) ops.push_back(op.at("op"));
  EXPECT_EQ(ops, (std::vector<std::string>{"create", "deactivate", "loop_extrude", "reactivate", "plane_cut"}));
  const auto cutInfo = info(saved).at("regions")[0].at("surface");
  EXPECT_TRUE(cutInfo.at("watertight").get<bool>()) << cutInfo.dump();
  {
    // 7. Reopen it, turn the view, step back in the History, export a glb, quit.
    Studio studio(home.path(), {saved.string()});
    ASSERT_TRUE(studio.started());
    ASSERT_TRUE(studio.waitForTitle("Cutaway Studio - hollow.json")) << "the document did not open";
    sleepMs(1000);
    const io::Image reopened = studio.screenshot("studio-reopened");
    EXPECT_GT(modelPixels(reopened), 5000);
    // 7a. Numpad 1 turns the view to the front (animated): the picture changes.
    studio.key("KP_1");
    sleepMs(1500);
    EXPECT_GT(changedPixels(reopened, studio.screenshot("studio-front"), 340, 100, 940, 700), 3000) << "Numpad 1 did not turn the view";
    // 7b. A click on "2. deactivate" in the History panel (one region above it) steps back to
    //     it: the autosave holds the two operations applied.
    studio.xdo("mousemove 1080 144");
    sleepMs(600);
    studio.xdo("click 1");
    EXPECT_TRUE(studio.waitForOperations(2, 15000)) << "a click in the History did not step back";
    studio.screenshot("studio-history-step-back");
    ASSERT_TRUE(studio.chooseFile("ctrl+e", glb)) << "Export did not write " << glb;
    sleepMs(1000);
    // The step back is an unsaved change: quitting asks first; D discards it.
    studio.key("ctrl+q");
    sleepMs(1000);
    studio.screenshot("studio-quit-asks");
    studio.key("d");
    EXPECT_EQ(studio.waitForExit(), 0);
  }
  const auto exported = info(glb);
  EXPECT_GT(exported.value("triangles", 0), 1000) << exported.dump().substr(0, 400);
}

}  // namespace
}  // namespace cutaway
