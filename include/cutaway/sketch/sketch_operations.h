#pragma once
/// The sketch module's Document operations (owada2003): create, cut, deactivate, reactivate,
/// extrude, loop_extrude, sweep (docs/document-format.md lists their parameters).

namespace cutaway::sketch {

/// The region sketch operations edit when a Document names none (parameter `region`).
inline constexpr const char* kDefaultRegion = "body";

/// Adds the sketch operations to the operation registry. Safe to call more than once.
void registerSketchOperations();

}  // namespace cutaway::sketch
