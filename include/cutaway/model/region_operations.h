#pragma once
/// The model layer's own Document operations on whole regions: add_primitive, import_mesh,
/// set_material, set_flags, rename_region, remove_region, transform_region
/// (docs/document-format.md lists their parameters).

namespace cutaway::model {

/// Adds the region operations to the operation registry (replacing earlier handlers of the same
/// names). Safe to call more than once and from several threads.
void registerRegionOperations();

}  // namespace cutaway::model
