#pragma once
/// Cutaway Studio's state and logic without a window: the Document and its undo history, the
/// view camera and its animation, stroke capture, the tools, files (open, save, autosave to a
/// recovery file, recent files, import, export) and the messages shown to the user. main.cpp
/// feeds it GLFW events and ui.cpp draws it; tests drive it directly.

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cutaway/geometry/camera.h"
#include "cutaway/model/history.h"
#include "studio_settings.h"
#include "tool.h"
#include "view_navigation.h"

namespace cutaway::studio {

struct StudioOptions {
  /// Folder for the recovery file and the recent-files list; empty: $CUTAWAY_STUDIO_HOME, else
  /// $XDG_STATE_HOME/cutaway-studio, else ~/.local/state/cutaway-studio.
  std::filesystem::path home;
  int viewWidth = 1280, viewHeight = 800;
  /// Voxels on a side of the volume the first Create makes (the sketch tool's default), 16..512.
  int sketchResolution = 256;
  /// Operations that can take long (applyLong: Create, extrusions, sweeps, cuts) run off the UI
  /// thread while the window stays responsive; false runs them at once (scripts, the tools' tests).
  bool backgroundOperations = true;
};

enum class MouseButton { Left, Right, Middle };

/// An action that would lose unsaved changes waits for the user's answer.
struct PendingAction {
  std::string what;  ///< "open FILE", "start a new document", "quit"
  std::function<void()> run;
};

class StudioApp {
 public:
  explicit StudioApp(StudioOptions options = {}, StudioSettings settings = {});
  ~StudioApp();

  const StudioOptions& options() const { return mOptions; }
  const StudioSettings& settings() const { return mSettings; }
  /// Replaces the settings and tells every tool (Tool::settingsChanged()).
  void setSettings(StudioSettings settings);

  // ------------------------------------------------------------------ document
  const model::Model& model() const { return mHistory->model(); }
  const model::Document& document() const { return mHistory->document(); }
  /// What the view shows: the current tool's preview, or the Document's model.
  const model::Model& displayModel() const;
  /// The planes the renderer clips displayModel() by (a cut being dragged); read after it.
  std::vector<geometry::Plane> displayClipPlanes() const;
  /// Counts every change of displayModel() (for caching on the GPU side).
  std::uint64_t displayVersion() const { return mDisplayVersion; }
  void touchDisplay() { ++mDisplayVersion; }
  /// Counts every change of the Document's model (apply, undo, redo, open, new).
  std::uint64_t documentVersion() const { return mDocumentVersion; }

  /// Applies and records an operation; on failure shows the message, leaves the model as it
  /// was and returns false.
  bool apply(model::Operation op, nlohmann::json* report = nullptr);
  bool canUndo() const { return mHistory->canUndo(); }
  bool canRedo() const { return mHistory->canRedo(); }
  /// Undo and redo say on the status line what they stepped over.
  void undo();
  void redo();
  /// The History panel: undoes or redoes until `count` operations are applied (0: the empty
  /// start; at most the applied plus the undone ones).
  void stepTo(std::size_t count);
  /// The operations the History panel lists: the applied ones, then the undone ones that redo
  /// brings back, in order; `applied` of them are applied.
  std::vector<const model::Operation*> historyList(std::size_t& applied) const;
  /// A short name of an operation for the History panel and the status line ("loop extrude",
  /// "divide flesh").
  static std::string describe(const model::Operation& op);
  bool dirty() const { return mHistory->dirty(); }

  // ------------------------------------------------------------------ files
  const std::filesystem::path& documentPath() const { return mPath; }
  /// Starts over with an empty document (no prompt; see requestNew()).
  void newDocument();
  /// Opens a Document, replaying it in the background with progress (see job()); the current
  /// document stays until the replay succeeds. Returns false when the file cannot be read.
  bool open(const std::filesystem::path& path);
  /// Opens a Document (.json) or imports a mesh (.obj .ply .stl .glb .gltf), by extension.
  bool openAny(const std::filesystem::path& path);
  /// Saves to documentPath() (asks for a name through saveAsRequested() when there is none).
  bool save();
  bool saveAs(const std::filesystem::path& path);
  /// Imports a mesh file as a new region (an import_mesh operation with the absolute path).
  bool importMesh(const std::filesystem::path& path);
  /// Exports the shown model by extension (.obj .ply .stl .glb), atomically.
  bool exportModel(const std::filesystem::path& path);
  /// Set by save() when a name is needed; the UI opens the Save As dialog and clears it.
  bool saveAsRequested = false;
  const std::vector<std::filesystem::path>& recentFiles() const { return mRecent; }

  /// Guarded actions: run at once when nothing is unsaved, else wait in pendingAction() for
  /// resolvePending(save / discard / cancel).
  void requestNew();
  void requestOpen(const std::filesystem::path& path);
  /// File > Open (Ctrl+O): asks about unsaved changes first, then sets openRequested for the
  /// UI's file chooser, whose pick goes to openAny without asking again.
  void requestOpenChooser();
  bool openRequested = false;
  /// The file name the Export dialog offers: the document's name with .glb, else model.glb.
  std::string exportName() const;
  void requestQuit();
  const std::optional<PendingAction>& pendingAction() const { return mPending; }
  enum class Answer { Save, Discard, Cancel };
  void resolvePending(Answer answer);
  bool quitRequested() const { return mQuit; }

  /// The recovery file (autosaved after every change, removed on save and on clean exit).
  std::filesystem::path recoveryPath() const;
  /// Whether a recovery file from an earlier session waits to be offered.
  bool recoveryOffered() const { return mRecoveryOffered; }
  void recover();
  void discardRecovery();
  /// Called on a clean exit: removes the recovery file.
  void shutdown();

  // ------------------------------------------------------------------ long work
  struct Job {
    std::string label;
    std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
    /// How long it has run: the window shows it busy after a quarter second.
    double seconds() const;
    std::atomic<double> fraction{0};
    std::atomic<bool> cancel{false};
    std::future<void> done;
    std::function<void()> finish;  ///< runs on the UI thread when done succeeds
    std::function<void()> ended;   ///< runs on the UI thread after finish, whatever the outcome
  };
  /// The background job in progress, or nullptr.
  Job* job() { return mJob.get(); }
  void cancelJob() {
    if (mJob) mJob->cancel = true;
  }
  /// Blocks until the background job ends (tests, quitting).
  void waitForJob();
  /// Applies and records a long operation (multiply) as the background job `label`, with its
  /// progress and Cancel: the shown model stays as it is until it succeeds; then `done` runs on
  /// the UI thread with the operation's report. Cancelled or failed, nothing changes (a note
  /// or a message says so); so too when the Document changed while it ran. `ended` runs on the
  /// UI thread last, whatever the outcome (a tool drops its preview there).
  void applyInBackground(std::string label, model::Operation op, std::function<void(const nlohmann::json& report)> done = {},
                         std::function<void()> ended = {});

  /// Applies and records an operation that may take a second (Create, an extrusion, a cut):
  /// as a background job `label` when StudioOptions::backgroundOperations, else at once. `done`
  /// runs on the UI thread when it succeeded (with its report); a refusal leaves all as it was.
  void applyLong(std::string label, model::Operation op, std::function<void(const nlohmann::json& report)> done = {});

  // ------------------------------------------------------------------ view
  geometry::Camera& camera() { return mCamera; }
  const geometry::Camera& camera() const { return mCamera; }
  void setViewSize(int width, int height);
  /// Sets the view at once (stopping any animation), as a tool's own view does (the Copy-paste
  /// tool's item view); the view size stays the window's. Counts as a view move (viewVersion()).
  void setCamera(const geometry::Camera& camera);
  /// Fits the shown model in the view (key F).
  void frame();
  /// Turns the view (eased) to a standard direction, world +y up, and frames the shown model.
  void showPreset(ViewPreset preset);
  /// The front view of the shown model, or the starting view when it is empty (key Home; New
  /// does it too).
  void resetView();
  /// How dragging with the right button turns the view.
  OrbitMode orbitMode = OrbitMode::Turntable;
  /// The automatic rotation: animates the view to `to` over `seconds` (eased).
  void animateTo(const geometry::Camera& to, double seconds = 0.5);
  bool animating() const { return mAnimation.active(); }
  /// Whether a button is held or the view is animating: the window skips the hidden lines'
  /// passes then (they double a frame on a software renderer), so strokes and drags stay fluid.
  bool interacting() const { return mDragButton.has_value() || mAnimation.active(); }
  /// The final camera of an animation in progress, or the current camera.
  const geometry::Camera& settledCamera() const { return mAnimation.active() ? mAnimation.destination() : mCamera; }
  /// Advances the animation and finished jobs; `now` in seconds (any monotonic clock).
  void update(double now);
  double now() const { return mNow; }
  /// Increments whenever the view moves (tools drop strokes drawn in an older view).
  std::uint64_t viewVersion() const { return mViewVersion; }

  // ------------------------------------------------------------------ input
  void mouseDown(MouseButton button, double x, double y);
  void mouseMove(double x, double y);
  void mouseUp(MouseButton button, double x, double y);
  void scroll(double steps);
  /// Esc: cancels the stroke being drawn, else the tool's pending input.
  void cancel();
  /// The stroke being drawn (view pixels), empty when none.
  const std::vector<Vec2>& liveStroke() const { return mLive; }

  // ------------------------------------------------------------------ tools and commands
  const std::vector<std::unique_ptr<Tool>>& tools() const { return mTools; }
  Tool& tool() { return *mTools[mToolIndex]; }
  const Tool& tool() const { return *mTools[mToolIndex]; }
  std::size_t toolIndex() const { return mToolIndex; }
  void setTool(std::size_t index);
  /// Studio's own commands: "new", "undo", "redo", "frame", "save", "help", "toon", "lines",
  /// "hidden_lines", "xray", "particles" (cycles the particle display), "quit".
  CommandTable appCommands();
  /// One of appCommands() by name, for a tool to show in its toolbar; throws for an unknown one.
  Command appCommand(const std::string& name);
  /// Runs the command `name` of appCommands(), else of the tool's commands() (an exception it
  /// throws becomes the error message); returns false for an unknown command.
  bool command(const std::string& name);
  /// The status line: the last message, else the tool's hint.
  std::string statusLine() const;

  // ------------------------------------------------------------------ messages
  /// An error for the message box (the model is unchanged); clears the error mark.
  void error(std::string text);
  /// A refused request: the message box says why and that nothing was changed; an Error that
  /// names a screen place (Error::pixel: where a stroke crosses itself, where a contour leaves
  /// the surface) marks it on screen until the next stroke or view change (errorMark).
  void refuse(const std::exception& e, const std::string& context = {});
  void refuse(std::string text);
  /// The place on screen the last refusal named, in framebuffer pixels, while it still applies.
  std::optional<Vec2> errorMark() const;
  /// A short note on the status line.
  void note(std::string text);
  const std::string& errorMessage() const { return mError; }
  void clearError() { mError.clear(); }

  /// Whether Shift was held when the last mouse button went down or up (the window layer sets
  /// it; a tool reads it for a stroke's modifier, e.g. the Section tool's straight sweep).
  bool shiftHeld = false;

  /// Display settings the UI edits.
  bool toon = true;
  bool silhouettes = true;
  /// Hidden silhouettes (cavities, tunnels, inner structures) as broken lines (owada2003's look).
  bool hiddenLines = true;
  /// The X-ray view (Alt+Z): surfaces half transparent, so what lies inside shows.
  bool xray = false;
  bool showHelp = false;
  /// How painted color particles are drawn: 0 not at all (the solid texture shows them on cut
  /// faces), 1 as soft billboards, 2 as small shaded capsules (render::ParticleDisplay).
  int particles = 0;

 private:
  // Each shown region's surface as last seen (insideChanges) with the signed volumes of its
  // components (none unless it is closed): shells positive, cavity walls negative.
  struct Cavities {
    std::string region;
    std::shared_ptr<const geometry::Mesh> surface;
    std::vector<double> volumes;
  };
  /// Cavities of each shown region of `model` whose surface is not in `known` (any thread).
  static std::vector<Cavities> measureCavities(const model::Model& model, const std::vector<Cavities>& known);
  void afterChange(bool documentReplaced = false);
  /// What the last change made inside the regions that the opaque view does not show (a
  /// cavity), as a note: "" when nothing. Updates mCavities to the model.
  /// `measured`: surfaces measured already (a background job measures its result on its thread).
  std::string insideChanges(std::vector<Cavities> measured = {});
  /// Puts insideChanges() on the status line after an operation; a tool's own note then keeps it.
  void noteInsideChanges(std::vector<Cavities> measured = {});
  void writeRecovery();
  void addRecent(const std::filesystem::path& path);
  void loadRecent();
  void saveRecent();
  /// Replays `doc` on a worker thread; on success it becomes the document (at `path`).
  void replayInBackground(std::string label, model::Document doc, std::filesystem::path path, bool recovered);
  /// Runs `work` on a worker thread; it sets job.finish to what the UI thread does on success.
  void startJob(std::string label, std::function<void(Job&)> work);

  StudioOptions mOptions;
  StudioSettings mSettings;
  std::filesystem::path mHome;
  std::unique_ptr<model::History> mHistory;
  std::filesystem::path mPath;
  std::vector<std::filesystem::path> mRecent;
  std::optional<PendingAction> mPending;
  bool mQuit = false;
  bool mRecoveryOffered = false;
  std::unique_ptr<Job> mJob;

  geometry::Camera mCamera;
  CameraAnimation mAnimation;
  double mNow = 0;
  std::uint64_t mViewVersion = 0;
  std::uint64_t mDisplayVersion = 1;
  std::uint64_t mDocumentVersion = 1;

  std::optional<MouseButton> mDragButton;
  bool mToolDrag = false;
  Vec2 mLast = Vec2::Zero();
  std::vector<Vec2> mLive;

  std::vector<std::unique_ptr<Tool>> mTools;
  std::size_t mToolIndex = 0;
  std::string mError, mNote;
  std::string mInsideNote;  // what the last operation left out of sight (noteInsideChanges)
  std::vector<Cavities> mCavities;  // as last seen
  std::optional<Vec2> mErrorMark;    // where the last refusal pointed (errorMark)
  std::uint64_t mErrorMarkView = 0;  // the view it was seen in
};

}  // namespace cutaway::studio
