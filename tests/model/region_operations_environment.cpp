// The model-layer tests' set-up: only the model's own region operations are registered, as a
// program that links cutaway::model and nothing above it can.

#include <gtest/gtest.h>

#include "cutaway/model/region_operations.h"

namespace {

class RegionOperationsEnvironment : public ::testing::Environment {
 public:
  void SetUp() override { cutaway::model::registerRegionOperations(); }
};

[[maybe_unused]] ::testing::Environment* const kEnvironment = ::testing::AddGlobalTestEnvironment(new RegionOperationsEnvironment);

}  // namespace
