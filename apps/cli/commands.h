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
  bool json = false;
};

struct RenderArgs {
  std::string file;
  std::string out;
  std::string camera;
  std::string size = "960x720";
  bool toon = false;
  bool noLines = false;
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

int runInfo(const InfoArgs& args);
int runCut(const CutArgs& args);
int runRun(const RunArgs& args);
int runRender(const RenderArgs& args);

}  // namespace cutaway::cli
