#include "studio_app.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <nlohmann/json.hpp>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/model/model_export.h"
#include "cutaway/model/volume_export.h"

namespace cutaway::studio {

namespace fs = std::filesystem;

namespace {

fs::path defaultHome() {
  if (const char* h = std::getenv("CUTAWAY_STUDIO_HOME"); h && *h) return h;
  if (const char* x = std::getenv("XDG_STATE_HOME"); x && *x) return fs::path(x) / "cutaway-studio";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".local/state/cutaway-studio";
  return fs::temp_directory_path() / "cutaway-studio";
}

using io::lowerExtension;

bool isLabelFile(const fs::path& p) { return lowerExtension(p) == ".nrrd" || lowerExtension(p) == ".nhdr"; }

// What Import reads: meshes, and label maps (one region per label).
bool isMeshFile(const fs::path& p) {
  const std::string ext = lowerExtension(p);
  return ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".glb" || ext == ".gltf" || isLabelFile(p);
}

// Paths inside operations are resolved from the document's folder; a document saved somewhere
// else keeps working when they are made absolute first.
void absolutizePaths(model::Document& doc) {
  const fs::path base = doc.baseDir.empty() ? fs::current_path() : fs::absolute(doc.baseDir);
  auto fix = [&](nlohmann::json& v) {
    if (v.is_string() && fs::path(v.get<std::string>()).is_relative()) v = (base / v.get<std::string>()).lexically_normal().string();
  };
  for (auto& op : doc.operations) {
    if (op.params.contains("path")) fix(op.params["path"]);
    if (op.params.contains("cap_images") && op.params["cap_images"].is_array())
      for (auto& v : op.params["cap_images"]) fix(v);
  }
}

}  // namespace

StudioApp::StudioApp(StudioOptions options, StudioSettings settings) : mOptions(std::move(options)), mSettings(std::move(settings)) {
  mHome = mOptions.home.empty() ? defaultHome() : mOptions.home;
  std::error_code ec;
  fs::create_directories(mHome, ec);
  mHistory = std::make_unique<model::History>();
  mCamera.width = std::max(1, mOptions.viewWidth);
  mCamera.height = std::max(1, mOptions.viewHeight);
  mTools = makeTools();
  for (auto& t : mTools) t->settingsChanged(*this);
  resetView();  // the starting view
  loadRecent();
  mRecoveryOffered = fs::exists(recoveryPath(), ec);
  tool().activated(*this);
}

void StudioApp::setSettings(StudioSettings settings) {
  mSettings = std::move(settings);
  for (auto& t : mTools) t->settingsChanged(*this);
}

StudioApp::~StudioApp() {
  if (mJob) {
    mJob->cancel = true;
    if (mJob->done.valid()) mJob->done.wait();
  }
}

const model::Model& StudioApp::displayModel() const {
  if (const model::Model* p = tool().preview(*this)) return *p;
  return model();
}

std::vector<geometry::Plane> StudioApp::displayClipPlanes() const { return tool().clipPlanes(*this); }

bool StudioApp::apply(model::Operation op, nlohmann::json* report) {
  // Only the trace needs the operation after a failed apply; keep a copy just then.
  std::optional<model::Operation> traced;
  if (mSettings.trace) traced = op;
  const auto t0 = std::chrono::steady_clock::now();
  auto ms = [](auto from) { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - from).count(); };
  try {
    mHistory->apply(std::move(op), report);
  } catch (const std::exception& e) {
    if (traced) {
      model::Document d;
      d.operations.push_back(std::move(*traced));
      std::fprintf(stderr, "failed: %s\n%s\n", e.what(), d.toJson().dump().c_str());
    }
    refuse(e);
    return false;
  }
  const double applied = ms(t0);
  const auto t1 = std::chrono::steady_clock::now();
  afterChange();
  noteInsideChanges();
  if (traced) std::fprintf(stderr, "%s: applied in %.0f ms, then %.0f ms to record it\n", traced->type.c_str(), applied, ms(t1));
  return true;
}

void StudioApp::undo() {
  if (!canUndo()) return note("Nothing to undo");
  const std::string what = describe(mHistory->document().operations.back());
  mHistory->undo();
  afterChange(true);
  note("Undone: " + what);
}

void StudioApp::redo() {
  if (!canRedo()) return note("Nothing to redo");
  mHistory->redo();
  afterChange(true);
  note("Redone: " + describe(mHistory->document().operations.back()));
}

void StudioApp::stepTo(std::size_t count) {
  const std::size_t applied = mHistory->document().operations.size();
  if (count > applied + mHistory->redoCount()) return;
  if (count == applied) return;
  while (mHistory->document().operations.size() > count) mHistory->undo();
  while (mHistory->document().operations.size() < count) mHistory->redo();
  afterChange(true);
  note(count == 0 ? "Back to the start: nothing applied" : "At step " + std::to_string(count) + ": " + describe(mHistory->document().operations.back()));
}

std::vector<const model::Operation*> StudioApp::historyList(std::size_t& applied) const {
  std::vector<const model::Operation*> list;
  for (const auto& op : mHistory->document().operations) list.push_back(&op);
  applied = list.size();
  for (std::size_t k = 0; k < mHistory->redoCount(); ++k) list.push_back(&mHistory->undone(k));
  return list;
}

std::string StudioApp::describe(const model::Operation& op) {
  std::string name = op.type;
  std::replace(name.begin(), name.end(), '_', ' ');
  for (const char* key : {"region", "name"})
    if (op.params.is_object() && op.params.contains(key) && op.params.at(key).is_string()) return name + " " + op.params.at(key).get<std::string>();
  return name;
}

void StudioApp::afterChange(bool documentReplaced) {
  mErrorMark.reset();
  touchDisplay();
  ++mDocumentVersion;
  if (documentReplaced) {
    for (auto& t : mTools) t->documentChanged(*this);
    insideChanges();  // the new baseline: undo and open say what they did themselves
    mInsideNote.clear();
  }
  writeRecovery();
}

void StudioApp::noteInsideChanges(std::vector<Cavities> measured) {
  mInsideNote = insideChanges(std::move(measured));
  if (!mInsideNote.empty()) mNote = mInsideNote;
}

std::vector<StudioApp::Cavities> StudioApp::measureCavities(const model::Model& model, const std::vector<Cavities>& known) {
  // Each shown region's closed shells (positive) and cavity walls (negative), made once per
  // surface: signed volumes mean inside and outside only on a closed surface.
  std::vector<Cavities> out;
  for (const auto& r : model.regions()) {
    if (!r.visible || r.deactivated || !r.surface || r.surface->empty()) continue;
    if (std::any_of(known.begin(), known.end(), [&](const Cavities& c) { return c.surface == r.surface; })) continue;
    Cavities c{r.name, r.surface, {}};
    if (geometry::analyzeTopology(*r.surface).watertight()) c.volumes = geometry::componentVolumes(*r.surface);
    out.push_back(std::move(c));
  }
  return out;
}

std::string StudioApp::insideChanges(std::vector<Cavities> measured) {
  std::vector<Cavities> known = mCavities;
  known.insert(known.end(), measured.begin(), measured.end());
  for (auto& c : measureCavities(model(), known)) known.push_back(std::move(c));
  std::vector<Cavities> now;
  for (const auto& r : model().regions()) {
    if (!r.visible || r.deactivated || !r.surface || r.surface->empty()) continue;
    const auto seen = std::find_if(known.begin(), known.end(), [&](const Cavities& c) { return c.surface == r.surface; });
    now.push_back(*seen);
    now.back().region = r.name;
  }
  // A hollow that another region fills (a divided core, a pasted part) is no cavity.
  auto filled = [&](double hollow) {
    for (const auto& c : now)
      for (const double v : c.volumes)
        if (v > 0 && std::abs(v - hollow) <= 0.02 * hollow) return true;
    return false;
  };
  auto cavities = [&](const Cavities& c, std::size_t& count, double& volume) {
    count = 0;
    volume = 0;
    for (const double v : c.volumes)
      if (v < 0 && !filled(-v)) {
        ++count;
        volume -= v;
      }
  };
  std::string said;
  for (const auto& c : now) {
    if (std::any_of(mCavities.begin(), mCavities.end(), [&](const Cavities& b) { return b.surface == c.surface; })) continue;  // unchanged
    std::size_t count = 0, countBefore = 0;
    double volume = 0, volumeBefore = 0;
    cavities(c, count, volume);
    const auto before = std::find_if(mCavities.begin(), mCavities.end(), [&](const Cavities& b) { return b.region == c.region; });
    if (before != mCavities.end()) cavities(*before, countBefore, volumeBefore);
    if (count <= countBefore && !(volume > volumeBefore * 1.001 + 1e-9)) continue;
    char text[200];
    if (count > countBefore)
      std::snprintf(text, sizeof text, "%sInside %s: %s closed %s of %.3g volume units", said.empty() ? "" : "; ", c.region.c_str(),
                    count - countBefore == 1 ? "a" : std::to_string(count - countBefore).c_str(), count - countBefore == 1 ? "cavity" : "cavities",
                    volume - volumeBefore);
    else
      std::snprintf(text, sizeof text, "%sInside %s: the closed cavities grew by %.3g volume units", said.empty() ? "" : "; ", c.region.c_str(),
                    volume - volumeBefore);
    said += text;
  }
  mCavities = std::move(now);
  return said.empty() || xray ? said : said + " (X-ray, Alt+Z, shows it)";
}

void StudioApp::writeRecovery() {
  std::error_code ec;
  if (!dirty()) {
    fs::remove(recoveryPath(), ec);
    return;
  }
  try {
    model::Document doc = document();
    absolutizePaths(doc);
    doc.view = mCamera;
    doc.metadata["recovery_of"] = mPath.string();
    doc.save(recoveryPath());
  } catch (const std::exception& e) {
    note(std::string("Autosave failed: ") + e.what());
  }
}

fs::path StudioApp::recoveryPath() const { return mHome / "recovery.json"; }

void StudioApp::recover() {
  mRecoveryOffered = false;
  model::Document doc;
  try {
    doc = model::Document::load(recoveryPath());
  } catch (const std::exception& e) {
    error(std::string("The recovery file cannot be read: ") + e.what());
    return;
  }
  fs::path original = doc.metadata.value("recovery_of", std::string());
  doc.metadata.erase("recovery_of");
  replayInBackground("Recovering", std::move(doc), original, true);
}

void StudioApp::discardRecovery() {
  mRecoveryOffered = false;
  std::error_code ec;
  fs::remove(recoveryPath(), ec);
}

void StudioApp::shutdown() {
  waitForJob();
  std::error_code ec;
  if (!mRecoveryOffered) fs::remove(recoveryPath(), ec);
}

void StudioApp::newDocument() {
  mHistory = std::make_unique<model::History>();
  mPath.clear();
  afterChange(true);
  resetView();
  note("New document");
}

bool StudioApp::open(const fs::path& path) {
  model::Document doc;
  try {
    doc = model::Document::load(path);
  } catch (const std::exception& e) {
    error(e.what());
    return false;
  }
  replayInBackground("Opening " + path.filename().string(), std::move(doc), path, false);
  return true;
}

void StudioApp::replayInBackground(std::string label, model::Document doc, fs::path path, bool recovered) {
  startJob(std::move(label), [doc = std::move(doc), path, recovered, this](Job& job) mutable {
    auto h = std::make_shared<model::History>(std::move(doc), [&job](double f, std::string_view) {
      job.fraction = f;
      return !job.cancel;
    });
    job.finish = [this, h, path, recovered]() mutable {
      mHistory = std::make_unique<model::History>(std::move(*h));
      if (recovered) mHistory->markUnsaved();  // not saved anywhere yet
      mPath = path;
      if (!recovered) addRecent(path);
      if (mHistory->document().view) {
        const int w = mCamera.width, hgt = mCamera.height;
        mCamera = *mHistory->document().view;
        mCamera.width = w;
        mCamera.height = hgt;
        ++mViewVersion;
      } else {
        frame();
      }
      afterChange(true);
      note(recovered ? std::string("Recovered the unsaved work of the last session") : "Opened " + path.string());
    };
  });
}

bool StudioApp::openAny(const fs::path& path) { return isMeshFile(path) ? importMesh(path) : open(path); }

bool StudioApp::save() {
  if (mPath.empty()) {
    saveAsRequested = true;
    return false;
  }
  return saveAs(mPath);
}

bool StudioApp::saveAs(const fs::path& path) {
  try {
    model::Document& doc = mHistory->document();
    absolutizePaths(doc);
    doc.view = mCamera;
    doc.save(path);  // atomic: a failed save leaves the old file as it was
  } catch (const std::exception& e) {
    error(e.what());
    return false;
  }
  mHistory->markSaved();
  mPath = path;
  addRecent(path);
  std::error_code ec;
  fs::remove(recoveryPath(), ec);
  note("Saved " + path.string());
  return true;
}

bool StudioApp::importMesh(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    error("Cannot import '" + path.string() + "': no such file");
    return false;
  }
  model::Operation op;
  op.params["path"] = fs::absolute(path).lexically_normal().string();
  if (isLabelFile(path)) {  // a label map: one region per label, voxelized and extracted (seconds)
    op.type = "import_labels";
    applyLong("Importing the labels of " + path.filename().string(), std::move(op), [this, path](const nlohmann::json& report) {
      frame();
      note("Imported " + std::to_string(report.value("labels", nlohmann::json::array()).size()) + " labels of " + path.string() + " as regions");
    });
    return true;
  }
  op.type = "import_mesh";
  while (mJob) waitForJob();  // a label map importing in the background comes first, not discarded
  op.params["name"] = model().uniqueName(path.stem().string().empty() ? "mesh" : path.stem().string());
  if (!apply(std::move(op))) return false;
  frame();
  note("Imported " + path.string());
  return true;
}

namespace {
std::string exportedNote(const fs::path& path, std::size_t files) {
  return "Exported " + path.string() +
         (files > 1 ? " (and " + std::to_string(files - 1) + " more files beside it: " + (lowerExtension(path) == ".nrrd" ? "the colors" : "material, textures") + ")"
                    : std::string());
}
}  // namespace

bool StudioApp::exportModel(const fs::path& path) {
  const std::string ext = lowerExtension(path);
  const bool volumes = ext == ".nrrd" || ext == ".vdb";
  if (volumes && mOptions.backgroundOperations) {
    // Voxelizing takes a second or more: a background job with progress and Cancel, on a copy
    // of what is shown (its surfaces shared). What would be refused is refused at once.
    auto shown = std::make_shared<const model::Model>(displayModel());
    try {
      model::checkVolumeExport(*shown, path);
    } catch (const std::exception& e) {
      error(e.what());
      return false;
    }
    startJob("Exporting " + path.filename().string(), [this, shown, path](Job& job) {
      model::VolumeExportOptions o;
      o.progress = [&job](double f, std::string_view) {
        job.fraction = std::clamp(f, 0.0, 1.0);
        return !job.cancel;
      };
      const std::size_t files = model::exportVolumes(*shown, path, o).size();
      job.finish = [this, path, files] { note(exportedNote(path, files)); };
    });
    return true;
  }
  std::vector<fs::path> written;
  try {
    written = volumes ? model::exportVolumes(displayModel(), path) : model::exportModel(displayModel(), path);
  } catch (const std::exception& e) {
    error(e.what());
    return false;
  }
  note(exportedNote(path, written.size()));
  return true;
}

void StudioApp::requestNew() {
  if (!dirty()) return newDocument();
  mPending = PendingAction{"start a new document", [this] { newDocument(); }};
}

void StudioApp::requestOpen(const fs::path& path) {
  if (!dirty() || isMeshFile(path)) {
    openAny(path);
    return;
  }
  mPending = PendingAction{"open " + path.filename().string(), [this, path] { open(path); }};
}

void StudioApp::requestOpenChooser() {
  if (!dirty()) {
    openRequested = true;
    return;
  }
  mPending = PendingAction{"open another file", [this] { openRequested = true; }};
}

std::string StudioApp::exportName() const { return mPath.empty() ? "model.glb" : mPath.stem().string() + ".glb"; }

void StudioApp::requestQuit() {
  if (!dirty()) {
    mQuit = true;
    return;
  }
  mPending = PendingAction{"quit", [this] { mQuit = true; }};
}

void StudioApp::resolvePending(Answer answer) {
  if (!mPending) return;
  PendingAction action = std::move(*mPending);
  mPending.reset();
  if (answer == Answer::Cancel) return;
  if (answer == Answer::Save && !save()) {
    if (saveAsRequested) mPending = std::move(action);  // ask for a name, then come back here
    return;
  }
  action.run();
}

void StudioApp::addRecent(const fs::path& path) {
  const fs::path p = fs::absolute(path).lexically_normal();
  mRecent.erase(std::remove(mRecent.begin(), mRecent.end(), p), mRecent.end());
  mRecent.insert(mRecent.begin(), p);
  if (mRecent.size() > 8) mRecent.resize(8);
  saveRecent();
}

void StudioApp::loadRecent() {
  std::ifstream in(mHome / "recent.json");
  if (!in) return;
  try {
    const auto j = nlohmann::json::parse(in);
    for (const auto& v : j)
      if (v.is_string()) mRecent.emplace_back(v.get<std::string>());
  } catch (const std::exception&) {
    mRecent.clear();  // a broken list is only a convenience lost
  }
}

void StudioApp::saveRecent() {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& p : mRecent) j.push_back(p.string());
  try {
    io::writeFileAtomic(mHome / "recent.json", j.dump(1));
  } catch (const std::exception&) {
  }
}

void StudioApp::startJob(std::string label, std::function<void(Job&)> work) {
  while (mJob) waitForJob();  // a finishing job may chain another
  mNote.clear();  // the status line names the job now, then what is said while it runs
  mJob = std::make_unique<Job>();
  mJob->label = std::move(label);
  Job* job = mJob.get();
  mJob->done = std::async(std::launch::async, [work, job] { work(*job); });
}

double StudioApp::Job::seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); }

void StudioApp::applyLong(std::string label, model::Operation op, std::function<void(const nlohmann::json&)> done) {
  if (mOptions.backgroundOperations) return applyInBackground(std::move(label), std::move(op), std::move(done));
  nlohmann::json report = nlohmann::json::object();
  if (apply(std::move(op), &report) && done) done(report);
}

void StudioApp::applyInBackground(std::string label, model::Operation op, std::function<void(const nlohmann::json&)> done,
                                  std::function<void()> ended) {
  waitForJob();  // a job still finishing changes the history first
  // The worker applies to a copy of the history (its snapshots share their data), so the UI
  // keeps drawing the current model and a cancel or an error leaves it as it was.
  auto copy = std::make_shared<model::History>(*mHistory);
  const std::uint64_t version = mDocumentVersion;
  // The surfaces already measured (unchanged ones are not measured again on the job's thread).
  std::vector<Cavities> known = mCavities;
  startJob(label, [this, label, copy, version, known = std::move(known), op = std::move(op), done = std::move(done)](Job& job) mutable {
    auto report = std::make_shared<nlohmann::json>(nlohmann::json::object());
    auto cancelled = [this, label, &job] { job.finish = [this, label] { note(label + ": cancelled, nothing was changed"); }; };
    try {
      copy->apply(std::move(op), report.get(), [&job](double f, std::string_view) {
        job.fraction = std::clamp(f, 0.0, 1.0);
        return !job.cancel;
      });
    } catch (const Error& e) {
      if (e.code() != ErrorCode::Cancelled) throw;  // refused when the job finishes, with its pixel
      return cancelled();
    }
    // An operation without progress reports cannot stop early: Cancel drops its result.
    if (job.cancel) return cancelled();
    // Measured here, off the UI thread: the surfaces the job made.
    auto measured = std::make_shared<std::vector<Cavities>>(measureCavities(copy->model(), known));
    job.finish = [this, copy, version, report, done, measured] {
      if (mDocumentVersion != version) return note("The document changed while the operation ran: nothing was changed");
      mHistory = std::make_unique<model::History>(std::move(*copy));
      afterChange();
      noteInsideChanges(std::move(*measured));
      if (done) done(*report);
    };
  });
  mJob->ended = std::move(ended);
}

void StudioApp::waitForJob() {
  if (!mJob) return;
  mJob->done.wait();
  update(mNow);
}

void StudioApp::setViewSize(int width, int height) {
  width = std::max(1, width);
  height = std::max(1, height);
  if (width == mCamera.width && height == mCamera.height) return;
  mCamera.width = width;
  mCamera.height = height;
  ++mViewVersion;
}

void StudioApp::setCamera(const geometry::Camera& camera) {
  mAnimation.stop();
  const int width = mCamera.width, height = mCamera.height;
  mCamera = camera;
  mCamera.width = width;
  mCamera.height = height;
  ++mViewVersion;
}

void StudioApp::frame() {
  mAnimation.stop();
  const geometry::Box3 box = displayModel().bounds();
  if (box.empty()) return note("Nothing to frame");
  frameBox(mCamera, box.lo, box.hi);
  ++mViewVersion;
}

void StudioApp::showPreset(ViewPreset preset) {
  const geometry::Box3 box = displayModel().bounds();
  geometry::Camera to = settledCamera();
  viewPreset(to, preset, box.lo, box.hi);
  animateTo(to, 0.35);
}

void StudioApp::resetView() {
  mAnimation.stop();
  geometry::Camera c;  // the starting view: from +z, 6 units out, +y up
  c.width = mCamera.width;
  c.height = mCamera.height;
  c.eye = Vec3(0, 0, 6);
  const geometry::Box3 box = displayModel().bounds();
  viewPreset(c, ViewPreset::Front, box.lo, box.hi);
  mCamera = c;
  ++mViewVersion;
}

void StudioApp::animateTo(const geometry::Camera& to, double seconds) {
  geometry::Camera target = to;
  target.width = mCamera.width;
  target.height = mCamera.height;
  try {
    target.validate();
  } catch (const std::exception& e) {
    return note(std::string("No automatic rotation: ") + e.what());
  }
  mAnimation.start(mCamera, target, mNow, seconds);
}

void StudioApp::update(double now) {
  mNow = now;
  if (mAnimation.active()) {
    mCamera = mAnimation.at(now);
    ++mViewVersion;
  }
  if (mJob && mJob->done.valid() && mJob->done.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    std::unique_ptr<Job> job = std::move(mJob);
    mNote.clear();  // notes said while it ran ("... waits until it is done") are over
    if (mSettings.trace) std::fprintf(stderr, "%s: done after %.0f ms\n", job->label.c_str(), job->seconds() * 1e3);
    try {
      job->done.get();
      const auto t0 = std::chrono::steady_clock::now();
      if (job->finish) job->finish();
      if (mSettings.trace)
        std::fprintf(stderr, "%s: %.0f ms to swap it in\n", job->label.c_str(), std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    } catch (const Error& e) {
      if (e.code() == ErrorCode::Cancelled) note(job->label + ": cancelled");
      else refuse(e, job->label + ": ");
    } catch (const std::exception& e) {
      error(job->label + ": " + e.what());
    }
    if (job->ended) job->ended();
  }
}

void StudioApp::mouseDown(MouseButton button, double x, double y) {
  if (mDragButton) return;
  if (mJob) return note(mJob->label + "... (Esc cancels): strokes and the view wait until it is done");
  mDragButton = button;
  mLast = Vec2(x, y);
  if (button != MouseButton::Left) {
    mAnimation.stop();
    return;
  }
  mNote.clear();
  mInsideNote.clear();
  mErrorMark.reset();
  try {
    mToolDrag = tool().pointerDown(*this, Vec2(x, y));
  } catch (const std::exception& e) {
    refuse(e);
    mToolDrag = true;  // swallow the rest of the press
  }
  if (!mToolDrag) mLive = {Vec2(x, y)};
}

void StudioApp::mouseMove(double x, double y) {
  if (!mDragButton) return;
  const Vec2 p(x, y);
  const Vec2 d = p - mLast;
  switch (*mDragButton) {
    case MouseButton::Left:
      if (mToolDrag) {
        try {
          tool().pointerDrag(*this, p);
        } catch (const std::exception& e) {
          refuse(e);
        }
      } else if (!mLive.empty() && (p - mLive.back()).norm() >= 1.5) {
        mLive.push_back(p);
      }
      break;
    case MouseButton::Right:
      orbit(mCamera, d.x(), d.y(), orbitMode);
      ++mViewVersion;
      break;
    case MouseButton::Middle:
      pan(mCamera, d.x(), d.y());
      ++mViewVersion;
      break;
  }
  mLast = p;
}

void StudioApp::mouseUp(MouseButton button, double x, double y) {
  if (!mDragButton || *mDragButton != button) return;
  mDragButton.reset();
  if (button != MouseButton::Left) return;
  if (mToolDrag) {
    mToolDrag = false;
    try {
      tool().pointerUp(*this, Vec2(x, y));
    } catch (const std::exception& e) {
      refuse(e);
    }
    return;
  }
  std::vector<Vec2> points = std::move(mLive);
  mLive.clear();
  if (points.empty()) return;  // cancelled with Esc
  if ((points.back() - Vec2(x, y)).norm() >= 1.5) points.emplace_back(x, y);
  if (mSettings.trace) {
    std::fprintf(stderr, "stroke %zu points:", points.size());
    for (const auto& q : points) std::fprintf(stderr, " %.0f,%.0f", q.x(), q.y());
    std::fprintf(stderr, "\n");
  }
  geometry::Stroke s(points);
  if (points.size() < 3 || s.length() < 6.0) return;  // a click, not a stroke
  if (s.looksClosed()) {
    // Drop the end points that overlap the start so the closing segment is not doubled.
    while (points.size() > 3 && (points.back() - points.front()).norm() < 3.0) points.pop_back();
    s = geometry::Stroke(points, true);
  }
  try {
    tool().stroke(*this, s);
  } catch (const std::exception& e) {
    refuse(e);
  }
}

void StudioApp::scroll(double steps) {
  if (mJob) return;  // the view waits, as strokes do: a chained operation uses it
  mAnimation.stop();
  zoom(mCamera, steps);
  ++mViewVersion;
}

void StudioApp::cancel() {
  if (!mLive.empty()) {
    mLive.clear();
    note("Stroke cancelled");
    return;
  }
  if (mJob) {
    cancelJob();
    return;
  }
  if (tool().cancel(*this)) note("Cancelled");
}

void StudioApp::setTool(std::size_t index) {
  if (index >= mTools.size() || index == mToolIndex) return;
  if (mJob) return note(mJob->label + "... (Esc cancels): the tool changes when it is done");
  tool().deactivated(*this);
  mToolIndex = index;
  tool().activated(*this);
  touchDisplay();
}

CommandTable StudioApp::appCommands() {
  return {
      {"new", "New", "Ctrl+N", "Start over with an empty document", true, [this] { requestNew(); }},
      {"undo", "Undo", "Ctrl+Z", "Undo the last operation", canUndo(), [this] { undo(); }},
      {"redo", "Redo", "Ctrl+Shift+Z", "Redo", canRedo(), [this] { redo(); }},
      {"frame", "Frame the model", "F", "Fit the model in the view", true, [this] { frame(); }},
      {"save", "Save", "Ctrl+S", "Save the document", true, [this] { save(); }},
      {"help", "Shortcuts", "F1", "Show or hide the shortcuts", true, [this] { showHelp = !showHelp; }},
      {"toon", "Toon shading", "T", "Toon shading on or off", true, [this] { toon = !toon; }},
      {"lines", "Silhouettes", "L", "Silhouettes on or off", true, [this] { silhouettes = !silhouettes; }},
      {"hidden_lines", "Hidden lines", "", "Silhouettes of hidden surfaces as broken lines, on or off", true, [this] { hiddenLines = !hiddenLines; }},
      {"xray", "X-ray", "Alt+Z", "See through the surfaces: cavities and inner structures show", true, [this] {
         xray = !xray;
         mInsideNote.clear();
         note(xray ? "X-ray on: the surfaces are half transparent (Alt+Z turns it off)" : "X-ray off");
       }},
      {"particles", "Particles", "", "Draw the painted color particles: off, billboards, capsules (in turn)", true, [this] {
         particles = (particles + 1) % 3;
         note(std::string("Particles: ") + (particles == 0 ? "off (cut faces show them)" : particles == 1 ? "billboards" : "capsules"));
       }},
      {"quit", "Quit", "Ctrl+Q", "Quit (asks first when there are unsaved changes)", true, [this] { requestQuit(); }},
  };
}

Command StudioApp::appCommand(const std::string& name) {
  for (Command& c : appCommands())
    if (c.name == name) return std::move(c);
  throw std::invalid_argument("no Studio command '" + name + "'");
}

bool StudioApp::command(const std::string& name) {
  if (mJob && name != "quit") {
    note(mJob->label + "... (Esc cancels): '" + name + "' waits until it is done");
    return true;
  }
  if (runCommand(appCommands(), name)) return true;
  try {
    return runCommand(tool().commands(*this), name);
  } catch (const std::exception& e) {
    refuse(e);
  }
  return true;
}

std::string StudioApp::statusLine() const {
  if (mJob) return mNote.empty() ? mJob->label + "..." : mNote;
  if (!mNote.empty()) return mNote;
  return tool().hint(*this);
}

void StudioApp::error(std::string text) {
  mError = std::move(text);
  mErrorMark.reset();
}

void StudioApp::refuse(std::string text) {
  static const std::string kUnchanged = "\n\nNothing was changed.";
  if (text.size() < kUnchanged.size() || text.compare(text.size() - kUnchanged.size(), kUnchanged.size(), kUnchanged) != 0) text += kUnchanged;
  error(std::move(text));
}

void StudioApp::refuse(const std::exception& e, const std::string& context) {
  refuse(context + e.what());
  if (const auto* err = dynamic_cast<const Error*>(&e); err && err->pixel()) {
    mErrorMark = Vec2((*err->pixel())[0], (*err->pixel())[1]);
    mErrorMarkView = mViewVersion;
  }
}

std::optional<Vec2> StudioApp::errorMark() const {
  if (mErrorMark && mErrorMarkView == mViewVersion) return mErrorMark;
  return std::nullopt;
}
void StudioApp::note(std::string text) {
  // What the last operation left out of sight stays said beside what its tool says about it.
  mNote = mInsideNote.empty() || text.empty() ? std::move(text) : text + ". " + mInsideNote;
}

}  // namespace cutaway::studio
