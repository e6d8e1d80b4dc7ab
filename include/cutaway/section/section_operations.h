#pragma once
/// The section module's Document operations (owada2008 sections 4 to 6): voxelize_region,
/// split, divide (docs/document-format.md lists their parameters, docs/section.md tells how
/// they behave).

namespace cutaway::section {

/// Adds the section operations to the operation registry. Safe to call more than once.
void registerSectionOperations();

}  // namespace cutaway::section
