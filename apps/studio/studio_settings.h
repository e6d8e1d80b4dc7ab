#pragma once
/// Settings from outside the logic (the command line, the environment), which main.cpp reads and
/// StudioApp owns; tools read what they need in Tool::settingsChanged() and ignore the rest.

#include <array>
#include <cstddef>
#include <filesystem>

namespace cutaway::studio {

struct StudioSettings {
  /// The cut explorer's cap texture images on the x, y and z = 0 planes (--cap-images); all
  /// three or none; none: the caps take the region colors.
  std::array<std::filesystem::path, 3> capImages;
  /// Print every stroke, every refused operation and the keys left to dialogs on stderr
  /// (main.cpp sets it from $CUTAWAY_STUDIO_TRACE).
  bool trace = false;
  /// While a cutting plane is dragged in a model of at least this many triangles, the cut
  /// explorer computes only the caps and has the renderer clip the surfaces (the full cut
  /// comes on release); smaller models are cut whole on every step.
  std::size_t capsOnlyDragTriangles = 250000;
  bool operator==(const StudioSettings&) const = default;
};

}  // namespace cutaway::studio
