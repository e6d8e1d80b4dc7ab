#pragma once
/// The settings of a plane cut as a user gives them, and the one parser of them: the `plane_cut`
/// operation's parameters, the `cutaway cut` command line and Studio's cut explorer all read
/// and write their cut through these functions.

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cutaway/cut/cap_texture.h"
#include "cutaway/cut/model_cut.h"
#include "cutaway/cut/plane_cut.h"

namespace cutaway::cut {

struct CutSettings {
  std::vector<Plane> planes;  ///< 1 to 3; each removes the side where n . x + d > 0
  std::string outer;          ///< the outer region; empty: the first visible region with a surface
  /// The inner regions; unset: every other visible region with a surface.
  std::optional<std::vector<std::string>> inner;
  /// Fill (true) or hollow (false) every inner region; unset: each region's hollowWhenCut.
  std::optional<bool> fillInner;
  std::optional<Color> capColor, wallColor;  ///< unset: the outer region's color darkened
  /// The cap texture's images on the x, y and z planes through the outer box (cuts-in-organs
  /// 3.2); unset: plain colors. Relative paths resolve against the Document's folder.
  std::optional<std::array<std::filesystem::path, 3>> capImages;
  ImageBlend blend = ImageBlend::InverseDistance;
  int capGrid = 256;  ///< texels on each side of a cap texture, 1..4096
};

/// Reads the parameters of a `plane_cut` operation (docs/document-format.md). Throws
/// Error(InvalidArgument) naming the parameter: `planes` missing, not 1 to 3 [a, b, c, d] of
/// finite numbers or with a zero normal; `inner` not region names; `cap_images` not three
/// paths; `cap_blend` not "inverse_distance" or "paper"; `cap_grid` outside 1..4096; colors.
CutSettings readCutSettings(const nlohmann::json& params);
/// The parameters of a `plane_cut` operation that readCutSettings() reads back as `settings`.
nlohmann::json cutParams(const CutSettings& settings);

/// The options of a ModelCutter for `settings`: loads the three cap images, resolving relative
/// paths against `baseDir`. Throws Error(Io or FileFormat) naming an image file that does not
/// load, Error(InvalidArgument) for a grid out of range.
ModelCutOptions modelCutOptions(const CutSettings& settings, const std::filesystem::path& baseDir = {});

/// One plane typed as "a,b,c,d" (the command line). `what` names it in messages, e.g.
/// "--plane '1,0,0'". Throws Error(InvalidArgument) for a value that is not a finite number,
/// not four values, or a zero normal.
Plane parsePlane(const std::string& text, const std::string& what);
/// Three image files typed as "X.png,Y.png,Z.png". Throws Error(InvalidArgument) naming `what`
/// when there are not three.
std::array<std::filesystem::path, 3> parseImageList(const std::string& text, const std::string& what);

/// Throws Error(InvalidArgument) when plane `index` (numbered from 0) removes none or all of
/// the points `positions` (the outer surface's vertices): a plane that misses is a mistake worth
/// naming. `what` names the plane and `meshName` the surface in the message.
void requirePlaneCuts(const Plane& plane, const std::vector<Vec3>& positions, const std::string& what, const std::string& meshName);

}  // namespace cutaway::cut
