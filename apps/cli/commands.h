#pragma once
// The cutaway command's subcommands. Each returns the process exit code and throws
// cutaway::Error on bad input (main() maps it to exit code 2).

#include <string>
#include <vector>

namespace cutaway::cli {

struct InfoArgs {
  std::string file;
  bool json = false;
};

struct RunArgs {
  std::vector<std::string> documents;
  std::string outDir;
  std::string exports = "glb,png";
  std::string size = "960x720";
  std::string particles = "none";  ///< none, billboards or meshes
  int volumeResolution = 512;  ///< nrrd/vdb: voxels along the model's longest side at most
  bool json = false;
};

struct RenderArgs {
  std::string file;
  std::string out;
  std::string camera;
  std::string size = "960x720";
  bool toon = false;
  bool noLines = false;
  bool hiddenLines = false;    ///< broken hidden silhouettes (on with --toon unless noHiddenLines)
  bool noHiddenLines = false;
  bool xray = false;
  bool orthographic = false;
  std::string particles = "none";  ///< none, billboards or meshes
};

struct CutArgs {
  std::string outer;
  std::vector<std::string> inners;
  std::vector<std::string> planes;
  std::string images;
  int grid = 256;
  bool fillInner = false;
  bool paperBlend = false;
  std::string outDir;
  bool json = false;
};

struct RepeatAnalyzeArgs {
  std::string source;
  std::string axis = "x";
  std::string roi;   ///< x0,y0,x1,y1 pixels; empty: the whole source
  int pixels = 1024;
  bool noAlign = false;
  std::string out;   ///< the analysis file to write; empty: none
  bool json = false;
};

struct RepeatPasteArgs {
  std::string source;
  std::string handles;
  std::string analysis;  ///< empty: the whole source stretches along the handle
  std::string axis = "x";
  int repetitions = 0;
  bool step1Only = false;
  std::size_t sample = 0;    ///< > 0: a mesh source sampled into about this many points first
  bool reconstruct = false;  ///< a point cloud with normals: write its Poisson surface instead
  std::string out;
  bool json = false;
};

struct RepeatStraightenArgs {
  std::string source;
  std::string stroke;  ///< x0,y0,x1,y1,...: pixels of the item window framing the aligned source
  std::string axis = "x";
  int pixels = 1024;
  bool noAlign = false;
  std::string out;
  bool json = false;
};

int runInfo(const InfoArgs& args);
int runRepeatAnalyze(const RepeatAnalyzeArgs& args);
int runRepeatPaste(const RepeatPasteArgs& args);
int runRepeatStraighten(const RepeatStraightenArgs& args);
int runCut(const CutArgs& args);
int runRun(const RunArgs& args);
int runRender(const RenderArgs& args);

}  // namespace cutaway::cli
