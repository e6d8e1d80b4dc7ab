#pragma once
/// NRRD volumes (teem's "nearly raw raster data", what 3D Slicer reads and writes): a text
/// header, then the voxels. Reads NRRD0001 to NRRD0005 with a 3D domain and at most one
/// non-spatial axis first (RGBA colors, vectors, a segmentation's layers): every integer and
/// floating type, raw, gzip or ASCII encoding, either byte order, data in the file or in the
/// one detached file a .nhdr names. Writes raw little-endian, or gzip.
///
/// Axes: Cutaway's world is written as NRRD's left-posterior-superior space as it is (world x,
/// y, z = L, P, S), the space 3D Slicer's files use; a file in right-anterior-superior or
/// left-anterior-superior space is turned into it when read. A mesh Cutaway exports and a
/// volume it exports therefore line up when both are loaded into 3D Slicer (which reads meshes
/// in LPS too). Cutaway's up (world y) is then Slicer's posterior axis.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cutaway/geometry/types.h"

namespace cutaway::io {

struct NrrdVolume {
  enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float, Double };
  Type type = Type::UInt8;
  /// Values per voxel: the length of the non-spatial first axis, 1 for a scalar volume.
  int components = 1;
  /// That axis' kind as written ("RGBA-color", "vector", "list"), empty for a scalar volume.
  std::string componentKind;
  Eigen::Vector3i dims = Eigen::Vector3i::Ones();  ///< voxels along the three spatial axes, each >= 1
  /// Column a: the world step from a voxel to the next along axis a (LPS, world units).
  Mat3 directions = Mat3::Identity();
  Vec3 origin = Vec3::Zero();  ///< world position of voxel (0, 0, 0)'s center (LPS)
  /// The header's key:=value lines, in order (a Slicer segmentation's Segment0_Name, ...).
  std::vector<std::pair<std::string, std::string>> keyValues;
  /// The detached data file read (a .nhdr's "data file"), empty when the data follow the header.
  std::filesystem::path dataFile;
  /// The voxels in this machine's byte order: components fastest, then x, y, z.
  std::vector<std::uint8_t> data;

  std::size_t voxelCount() const { return std::size_t(dims.x()) * std::size_t(dims.y()) * std::size_t(dims.z()); }
  /// Bytes of one value of `type`.
  std::size_t valueBytes() const;
  /// Value `component` of voxel `voxel` (x fastest) as a double.
  double value(std::size_t voxel, int component = 0) const;
  /// The value of a key:=value line, or empty when there is none.
  std::string keyValue(std::string_view key) const;
};

/// A segment of a 3D Slicer segmentation, as its SegmentN_ fields describe it.
struct NrrdSegment {
  std::string name;            ///< SegmentN_Name (empty when absent)
  std::optional<Color> color;  ///< SegmentN_Color ("r g b" in [0, 1], clamped), when given
  long long labelValue = 0;    ///< SegmentN_LabelValue: its voxels' value
  int layer = 0;               ///< SegmentN_Layer: the component (list axis) it is in
};

/// The segments a Slicer .seg.nrrd names, in SegmentN order; fields without a LabelValue are
/// left out. Empty for a plain label map.
std::vector<NrrdSegment> slicerSegments(const NrrdVolume& volume);

/// The NRRD type name of `type` ("uint8", "float", ...).
const char* nrrdTypeName(NrrdVolume::Type type);

struct NrrdWriteOptions {
  bool gzip = false;  ///< gzip-compress the voxels (what Slicer writes); raw otherwise
};

/// Writes `volume` atomically (a temporary file, then rename). Throws Error(InvalidArgument)
/// when `data` does not hold dims x components values, Error(Io) naming the path.
void saveNrrd(const std::filesystem::path& path, const NrrdVolume& volume, const NrrdWriteOptions& options = {});

/// Reads a .nrrd file, or a .nhdr and the data file it names. Throws Error(FileNotFound)
/// naming the file, Error(FileFormat) naming the file and the field or the problem (a missing
/// field, a bad value, too few bytes, an unsupported encoding or dimension).
NrrdVolume loadNrrd(const std::filesystem::path& path);

/// Parses NRRD bytes in memory; `name` is used in messages and `folder` resolves a detached
/// data file.
NrrdVolume parseNrrd(std::string_view bytes, const std::string& name, const std::filesystem::path& folder = {});

}  // namespace cutaway::io
