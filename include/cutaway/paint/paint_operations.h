#pragma once
/// The paint module's Document operations (owada2008 sections 4 and 7): paint (an example
/// particle on the section), erase_particle, fill (a region's background color) and multiply
/// (the examples into 3D: particles and a solid texture). docs/document-format.md lists their
/// parameters, docs/paint.md tells how they behave.

namespace cutaway::paint {

/// Adds the paint operations to the operation registry. Safe to call more than once.
void registerPaintOperations();

}  // namespace cutaway::paint
