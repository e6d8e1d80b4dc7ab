// The headers nearly every Cutaway translation unit parses (Eigen through geometry/types.h,
// nlohmann::json through model/document.h, the standard library), precompiled once per target
// kind when CUTAWAY_PCH is ON: about 3 s of parsing saved per file, on a 2-core CI machine.
// Nothing of Cutaway's own belongs here: a change to it would rebuild everything.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
