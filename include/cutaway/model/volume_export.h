#pragma once
/// Export of a whole Model as volumes: a label map (one label per region; where regions nest,
/// the innermost wins) with the regions' colors beside it (painted regions' solid textures),
/// and each region's signed distance, on one lattice. Written as NRRD (3D Slicer) and, when
/// Cutaway is built with OpenVDB, as a .vdb file (Blender, Houdini).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cutaway/model/model.h"
#include "cutaway/progress.h"
#include "cutaway/volume/grid.h"

namespace cutaway::model {

struct VolumeExportOptions {
  /// World length of an exported voxel's edge; 0: the finest voxel of the exported regions'
  /// volumes, or the model's longest side / 256 where none has a volume.
  double voxelSize = 0;
  /// Voxels along the lattice's longest side at most, padding included (a coarser voxel
  /// otherwise); 8 to kMaxGridResolution.
  int maxResolution = 512;
  int padding = 2;     ///< voxels of empty space kept around the model on every side, >= 1
  double band = 3.0;   ///< signed distances are clamped to this many voxels, >= 1
  ProgressFn progress; ///< called with the fraction done; returning false cancels
};

/// The volumes of the visible, active regions (what the mesh export writes) on one lattice.
/// A region whose surface is its volume's (no cut, no hidden part) is sampled from its volume;
/// one with only a surface, or whose surface a cut or a deactivation changed, is voxelized from
/// that surface, so the label map holds what the exported mesh holds.
struct VolumeExport {
  volume::Index3 dims = volume::Index3::Zero();
  volume::GridTransform transform;  ///< voxel (i, j, k)'s center is transform.toWorld(i, j, k)
  struct Label {
    std::string region;   ///< the region's name
    Color color;          ///< its material color
    std::size_t voxels = 0;  ///< voxels holding this label
    double volume = 0;    ///< the region's own volume (its closed surface's, or its voxels')
  };
  std::vector<Label> labels;  ///< label k (from 1) is labels[k - 1]
  std::vector<std::uint16_t> labelMap;  ///< per voxel (x fastest): 0 outside every region
  /// Per voxel, packed RGBA (volume::packColor): the labelled region's solid texture where it
  /// is painted, else its material color; 0 (transparent) outside.
  std::vector<std::uint32_t> colors;
  /// Per label, its region's signed distance (< 0 inside, world units, clamped to the band) on
  /// this lattice.
  std::vector<volume::ScalarGrid> distances;

  std::size_t voxelCount() const { return std::size_t(dims.x()) * std::size_t(dims.y()) * std::size_t(dims.z()); }
};

/// Throws Error(InvalidArgument) when no visible region has a surface or a volume, or an option
/// is out of range; Error(Cancelled) when `progress` says stop.
VolumeExport volumeExport(const Model& model, const VolumeExportOptions& options = {});

/// The lattice volumeExport() would use (voxel (i, j, k) at its toWorld(i, j, k)) and its dims,
/// without computing any voxel: a cheap check of the options and the model before anything is
/// written. Throws what volumeExport() does.
volume::GridTransform volumeLattice(const Model& model, const VolumeExportOptions& options = {}, volume::Index3* dims = nullptr);

/// Writes the model's volumes by `path`'s extension, each file atomically, and returns the
/// files written:
/// - ".nrrd": the label map at `path` (uint8, or uint16 past 255 regions), with 3D Slicer's
///   segmentation fields (each label's name, color and extent, so Slicer shows a segmentation
///   with the regions' names), and the colors as RGBA uint8 at "<stem>.rgba.nrrd" beside it
///   ("x.seg.nrrd" -> "x.rgba.nrrd").
/// - ".vdb": a FloatGrid per region (a level set named after the region, its signed distance)
///   and a Vec3 "color" grid; throws Error(Unsupported) when this build has no OpenVDB
///   (vdbExportAvailable()).
/// The two NRRD files are written under temporary names and renamed when both are complete.
/// Messages name `path`. Throws Error(InvalidArgument) for another extension.
std::vector<std::filesystem::path> exportVolumes(const Model& model, const std::filesystem::path& path,
                                                 const VolumeExportOptions& options = {});

/// What exportVolumes() would refuse, checked without computing a voxel: the extension, OpenVDB
/// for .vdb, the options and the model's lattice. Throws what exportVolumes() does, naming
/// `path`. The CLI and Studio call it before writing anything.
void checkVolumeExport(const Model& model, const std::filesystem::path& path, const VolumeExportOptions& options = {});

/// Whether this build writes .vdb files (CUTAWAY_WITH_OPENVDB).
bool vdbExportAvailable();

}  // namespace cutaway::model
