#pragma once
/// The sketch module's Document operations (owada2003): create, cut, deactivate, reactivate,
/// extrude, loop_extrude, sweep (docs/document-format.md lists their parameters).

namespace cutaway::sketch {

/// Sketch operations edit the region their parameter `region` names, by default
/// kDefaultRegion (sketch/sketch_volume.h).

/// Adds the sketch operations to the operation registry. Safe to call more than once.
void registerSketchOperations();

}  // namespace cutaway::sketch
