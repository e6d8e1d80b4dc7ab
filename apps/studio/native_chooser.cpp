#include "native_chooser.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "file_dialog.h"

extern char** environ;

namespace cutaway::studio {

namespace fs = std::filesystem;

namespace {

bool onPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string dirs = path;
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    if (!dir.empty() && access((fs::path(dir) / program).c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

// "*.json *.obj" from {".json", ".obj"}, upper-case spellings too (files from other systems).
std::string patterns(const std::vector<std::string>& extensions) {
  std::string out;
  for (const std::string& e : extensions) {
    std::string upper = e;
    for (char& c : upper) c = char(std::toupper(static_cast<unsigned char>(c)));
    out += (out.empty() ? "*" : " *") + e;
    if (upper != e) out += " *" + upper;
  }
  return out;
}

// Everything readable now from a non-blocking pipe, appended to `into`.
void drain(int fd, std::string& into) {
  char buf[4096];
  for (ssize_t n; fd >= 0 && (n = read(fd, buf, sizeof buf)) > 0;) into.append(buf, std::size_t(n));
}

// GTK (zenity) and Qt (kdialog) exit 1 when they cannot open the display, as on a cancel; they
// say so on standard error.
bool couldNotOpenDisplay(const std::string& errors) {
  std::string lower = errors;
  for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
  return lower.find("cannot open display") != std::string::npos || lower.find("could not connect to display") != std::string::npos ||
         lower.find("cannot connect to x server") != std::string::npos;
}

}  // namespace

ChooserKind chooserKind() {
  if (const char* chosen = std::getenv("CUTAWAY_FILE_CHOOSER")) {
    const std::string c = chosen;
    return c == "zenity" ? ChooserKind::Zenity : c == "kdialog" ? ChooserKind::Kdialog : ChooserKind::Builtin;
  }
  const char* x = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if (!(x && *x) && !(wayland && *wayland)) return ChooserKind::Builtin;
  if (onPath("zenity")) return ChooserKind::Zenity;
  if (onPath("kdialog")) return ChooserKind::Kdialog;
  return ChooserKind::Builtin;
}

const char* chooserName(ChooserKind kind) {
  switch (kind) {
    case ChooserKind::Zenity: return "zenity";
    case ChooserKind::Kdialog: return "kdialog";
    default: return "builtin";
  }
}

std::vector<std::string> chooserCommand(ChooserKind kind, const FileRequest& request, const fs::path& dir) {
  // Where it opens: the folder (with its trailing slash), or the default name in it for a save.
  const std::string start = request.save && !request.defaultName.empty() ? (dir / request.defaultName).string() : (dir / "").string();
  const std::string shown = patterns(request.extensions);
  if (kind == ChooserKind::Kdialog) {
    std::string filter = shown.empty() ? "*|All files" : shown + "|" + request.title + "\n*|All files";
    return {"kdialog", "--title", request.title, request.save ? "--getsavefilename" : "--getopenfilename", start, filter};
  }
  std::vector<std::string> argv{"zenity", "--file-selection", "--title=" + request.title, "--filename=" + start};
  if (request.save) {
    argv.push_back("--save");
    argv.push_back("--confirm-overwrite");
  }
  if (!shown.empty()) argv.push_back("--file-filter=" + shown + " | " + shown);
  argv.push_back("--file-filter=All files | *");
  return argv;
}

bool ChooserProcess::start(const std::vector<std::string>& argv) {
  stop();
  int out[2], err[2];
  if (argv.empty() || pipe2(out, O_CLOEXEC) != 0) return false;
  if (pipe2(err, O_CLOEXEC) != 0) {
    close(out[0]);
    close(out[1]);
    return false;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err[1], 2);  // toolkits' warnings, read for a display failure
  std::vector<std::string> args = argv;
  std::vector<char*> cargv;
  for (auto& a : args) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  const int rc = posix_spawnp(&mPid, cargv[0], &fa, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(out[1]);
  close(err[1]);
  if (rc != 0) {
    close(out[0]);
    close(err[0]);
    mPid = -1;
    return false;
  }
  for (int fd : {out[0], err[0]}) fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
  mOut = out[0];
  mErr = err[0];
  mOutput.clear();
  mErrors.clear();
  mPath.clear();
  mProblem.clear();
  return true;
}

ChooserProcess::Outcome ChooserProcess::poll() {
  if (mPid < 0) return mPath.empty() ? Outcome::Failed : Outcome::Chosen;
  drain(mOut, mOutput);
  drain(mErr, mErrors);
  int status = 0;
  const pid_t done = waitpid(mPid, &status, WNOHANG);
  if (done == 0) return Outcome::Running;
  const int waitError = done < 0 ? errno : 0;
  drain(mOut, mOutput);
  drain(mErr, mErrors);
  for (int* fd : {&mOut, &mErr}) {
    if (*fd >= 0) close(*fd);
    *fd = -1;
  }
  mPid = -1;
  const std::string line = mOutput.substr(0, mOutput.find('\n'));
  const bool exited = done > 0 && WIFEXITED(status);
  if (exited && WEXITSTATUS(status) == 1 && !couldNotOpenDisplay(mErrors)) return Outcome::Cancelled;
  // Its exit status is lost where something else reaped it (SIGCHLD ignored): what it printed
  // still says what was chosen.
  if (((exited && WEXITSTATUS(status) == 0) || waitError == ECHILD) && !line.empty()) {
    mPath = line;
    return Outcome::Chosen;
  }
  const std::string said = mErrors.substr(0, std::min(mErrors.find('\n'), std::size_t(160)));
  mProblem = waitError ? std::string("lost track of it: ") + std::strerror(waitError)
             : couldNotOpenDisplay(mErrors) ? "it could not open the display (" + said + ")"
             : WIFSIGNALED(status)          ? "it was ended by signal " + std::to_string(WTERMSIG(status))
             : WEXITSTATUS(status) == 0     ? std::string("it named no file")
                                            : "it exited with code " + std::to_string(WEXITSTATUS(status));
  return Outcome::Failed;
}

void ChooserProcess::stop() {
  if (mPid > 0) {
    kill(mPid, SIGKILL);  // nothing of it needs saving
    while (waitpid(mPid, nullptr, 0) < 0 && errno == EINTR) {
    }
    mPid = -1;
  }
  for (int* fd : {&mOut, &mErr}) {
    if (*fd >= 0) close(*fd);
    *fd = -1;
  }
}

ChooserProcess::~ChooserProcess() { stop(); }

}  // namespace cutaway::studio
