#pragma once
/// Label maps as regions (the `import_labels` operation): a segmentation from 3D Slicer or any
/// NRRD label volume becomes one signed distance volume per label, all on one isotropic lattice,
/// so a segmented organ with its vessels is cut, divided and painted like any Model.

#include <string>
#include <vector>

#include "cutaway/geometry/types.h"
#include "cutaway/io/nrrd.h"
#include "cutaway/progress.h"
#include "cutaway/volume/grid.h"

namespace cutaway::section {

struct LabelImportOptions {
  /// Voxels along the lattice's longest side, padding included; 0: the file's finest voxel
  /// spacing, coarsened to at most 256 voxels. Otherwise 16 to kMaxGridResolution.
  int resolution = 0;
  /// Label values to import; empty: every non-zero value.
  std::vector<long long> labels;
  /// Binomial [1 2 1]/4 blur passes over each label's voxels before its surface is taken (0 to
  /// 4; each pass rounds the voxel steps of a binary map by about 0.7 voxel, as 3D Slicer's
  /// closed-surface smoothing does; 0 keeps the steps).
  int smoothing = 1;
  int padding = 3;    ///< voxels of empty space around the labels' box, >= 1
  double band = 3.0;  ///< distances clamped to this many voxels (the volumes' background), >= 1
  ProgressFn progress;
};

/// One label of the file as a volume.
struct ImportedLabel {
  long long value = 0;  ///< the label value in the file
  int layer = 0;        ///< the file's layer (a Slicer segmentation's list axis), 0 for a 3D file
  std::string name;     ///< Slicer's SegmentN_Name for it, else "label-<value>"
  std::optional<Color> color;  ///< Slicer's SegmentN_Color, when the file names one
  std::size_t fileVoxels = 0;  ///< voxels of the file holding it
  /// Signed distance (< 0 inside, world units, LPS as Cutaway's x, y, z) on the shared lattice:
  /// the file's voxels of this label, smoothed and resampled (trilinear occupancy; its 0.5 level
  /// is the surface), exact Euclidean distance beyond a voxel of it. Two labels that meet get values
  /// of opposite sign and equal size across their boundary, so their surfaces meet.
  volume::ScalarGrid volume;
};

/// Every (chosen) label of `labels` as a volume, in order of layer and value. A file with one
/// component per voxel is one layer; with several (a segmentation's overlapping layers, kind
/// "list"), each is a layer. Throws Error(InvalidArgument) naming the file's problem: values
/// that are not whole numbers (an image, not a label map), no non-zero label, a chosen label
/// absent, more than 1000 labels, or a lattice over kMaxGridResolution; Error(Cancelled).
std::vector<ImportedLabel> labelVolumes(const io::NrrdVolume& labels, const std::string& name, const LabelImportOptions& options = {});

}  // namespace cutaway::section
