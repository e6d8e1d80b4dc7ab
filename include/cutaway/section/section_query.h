#pragma once
/// Questions other modules ask of a split model: where its section is, and which region a
/// stroke on it lies in (the paint module paints where the section module divides).

#include <optional>
#include <string>
#include <vector>

#include "cutaway/geometry/plane.h"
#include <nlohmann/json.hpp>

#include "cutaway/model/model.h"

namespace cutaway::section {

/// A plane parameter [a, b, c, d] (a x + b y + c z + d = 0) of an operation; throws
/// Error(InvalidArgument) naming the entry that is not a number, or a zero or non-finite normal.
geometry::Plane parsePlaneParameter(const nlohmann::json& j);

/// The plane of the current split: that of the shown region with a volume named `region` (any
/// such region when empty) whose surface is masked by a split; nullopt when the model is not split.
std::optional<geometry::Plane> currentSectionPlane(const model::Model& model, const std::string& region = "");

/// The region a set of section points lies in: the smallest shown region with a volume holding
/// the most of them. Throws Error(InvalidStroke) when they lie outside every region.
std::string regionUnder(const model::Model& model, const std::vector<Vec3>& points);

}  // namespace cutaway::section
