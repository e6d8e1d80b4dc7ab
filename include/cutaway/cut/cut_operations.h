#pragma once
/// The cut module's Document operation: plane_cut (cuts-in-organs), whose parameters
/// cut/cut_settings.h reads. With OperationContext::report set it reports the outer cut's
/// intersection_points, cap_triangles, loops, holes, filled_inner, covered_texels and
/// ms {images, prepare, geometry, texture}.

namespace cutaway::cut {

/// Adds plane_cut to the operation registry. Safe to call more than once.
void registerCutOperations();

}  // namespace cutaway::cut
