// Volume export of a Model (model/volume_export.h): the lattice, each region's signed
// distance on it, the label map (innermost wins) and the colors, then the files.

#include "cutaway/model/volume_export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/nrrd.h"
#include "cutaway/io/vdb.h"
#include "cutaway/parallel.h"
#include "cutaway/volume/color_grid.h"
#include "cutaway/volume/dense_field.h"
#include "cutaway/volume/mesh_to_volume.h"

namespace cutaway::model {

namespace {

namespace fs = std::filesystem;
using volume::Index3;

bool exportedVolume(const Region& r) { return r.visible && !r.deactivated && ((r.surface && !r.surface->empty()) || r.volume); }

// Whether the region's surface is what its volume says: no cut replaced it, no part is hidden.
bool surfaceIsVolume(const Region& r) {
  return r.volume && (!r.surface || (r.deactivatedParts.empty() && r.groupColors.empty() && r.groupTextures.empty()));
}

geometry::Box3 regionBox(const Region& r) {
  geometry::Box3 b;
  if (r.surface && !r.surface->empty()) {
    for (const Vec3& p : r.surface->positions) b.extend(p);
    return b;
  }
  const auto& g = *r.volume;
  b.extend(g.transform().toWorld(Vec3::Zero()));
  b.extend(g.transform().toWorld((g.dims() - Index3::Ones()).cast<double>()));
  return b;
}

// Step 1: the lattice. The voxel is the finest region volume's (its lattice kept, so a sketched
// model's voxels are exported as they are) or the box's longest side / 256, coarsened to the
// resolution cap; the box is the regions' boxes with the padding.
void chooseLattice(const std::vector<const Region*>& regions, const VolumeExportOptions& o, VolumeExport& out) {
  geometry::Box3 box;
  const volume::ScalarGrid* finest = nullptr;
  for (const Region* r : regions) {
    box.extend(regionBox(*r));
    if (r->volume && (!finest || r->volume->transform().voxelSize < finest->transform().voxelSize)) finest = &*r->volume;
  }
  const double longest = box.size().maxCoeff();
  double h = o.voxelSize > 0 ? o.voxelSize : finest ? finest->transform().voxelSize : longest / 256;
  if (!(h > 0)) h = 1;
  h = std::max(h, longest / double(std::max(1, o.maxResolution - 2 * o.padding - 2)));  // the cap counts the padding
  // The finest region's own lattice where its voxel is kept, else one from the box's corner.
  const bool ownLattice = finest && o.voxelSize <= 0 && h == finest->transform().voxelSize;
  const Vec3 anchor = ownLattice ? finest->transform().origin : box.lo;
  const Vec3 lo = box.lo.array() - o.padding * h;
  const Vec3 hi = box.hi.array() + o.padding * h;
  // The lattice through `anchor` with voxel h, covering [lo, hi].
  const Vec3 first = anchor.array() + ((lo - anchor) / h).array().floor() * h;
  out.transform = volume::GridTransform{first, h};
  for (int a = 0; a < 3; ++a) out.dims[a] = std::max(1, int(std::ceil((hi[a] - first[a]) / h)) + 1);
  if ((out.dims.array() > volume::kMaxGridResolution).any())
    throw Error(ErrorCode::InvalidArgument, "volume export: the lattice would be " + std::to_string(out.dims.x()) + " x " + std::to_string(out.dims.y()) + " x " +
                                                std::to_string(out.dims.z()) + " voxels, over " + std::to_string(volume::kMaxGridResolution) + " (choose a larger voxel)");
}

// Step 2: one region's signed distance at the lattice's voxel centers, clamped to the band.
volume::DenseField regionField(const Region& r, const VolumeExport& lattice, double band) {
  volume::DenseField f;
  f.dims = lattice.dims;
  f.transform = lattice.transform;
  f.values.resize(lattice.voxelCount());
  const float clamp = float(band * lattice.transform.voxelSize);
  volume::ScalarGrid voxelized;
  const volume::ScalarGrid* grid = surfaceIsVolume(r) ? &*r.volume : nullptr;
  if (!grid) {
    // The surface, voxelized at about the lattice's voxel, then sampled (within a voxel).
    const geometry::Box3 b = regionBox(r);
    volume::VoxelizeOptions vo;
    vo.band = band + 1;
    vo.resolution = std::clamp(int(std::ceil(b.size().maxCoeff() / lattice.transform.voxelSize)) + 2 * vo.padding + 1, 16, volume::kMaxGridResolution);
    voxelized = volume::meshToVolume(*r.surface, vo);
    grid = &voxelized;
  }
  const bool sameLattice = grid->transform() == lattice.transform;
  parallelFor(std::size_t(f.dims.z()), [&](std::size_t k) {
    for (int j = 0; j < f.dims.y(); ++j)
      for (int i = 0; i < f.dims.x(); ++i) {
        const double d = sameLattice ? grid->get(i, j, int(k)) : grid->sample(lattice.transform.toWorld(Vec3(i, j, double(k))));
        f.values[f.index(i, j, int(k))] = std::clamp(float(d), -clamp, clamp);
      }
  });
  return f;
}

double regionVolume(const Region& r, const volume::DenseField& field) {
  if (r.surface && !r.surface->empty()) return std::abs(geometry::signedVolume(*r.surface));
  std::size_t n = 0;
  for (float v : field.values) n += v < 0;
  return double(n) * std::pow(field.transform.voxelSize, 3);
}

// Step 3: the label map and the colors; a voxel goes to the smallest region holding it.
void labelVoxels(const Region& r, std::uint16_t label, const volume::DenseField& field, std::vector<double>& ownerVolume, VolumeExport& out) {
  const auto texture = r.derived.get<volume::SolidTexture>();
  const std::uint32_t plain = volume::packColor(r.material.color);
  const double volume = out.labels[label - 1u].volume;
  parallelFor(std::size_t(field.dims.z()), [&](std::size_t k) {
    for (int j = 0; j < field.dims.y(); ++j)
      for (int i = 0; i < field.dims.x(); ++i) {
        const std::size_t v = field.index(i, j, int(k));
        if (!(field.values[v] < 0) || !(volume < ownerVolume[v])) continue;
        ownerVolume[v] = volume;
        out.labelMap[v] = label;
        out.colors[v] = texture ? texture->sample(field.transform.toWorld(Vec3(i, j, double(k)))) : plain;
      }
  });
}

fs::path colorsPath(const fs::path& labels) {
  std::string stem = labels.stem().string();
  if (stem.size() > 4 && stem.ends_with(".seg")) stem.resize(stem.size() - 4);
  return labels.parent_path() / (stem + ".rgba.nrrd");
}

// Each label's index box as Slicer writes it ("i0 i1 j0 j1 k0 k1"), in one pass over the map.
std::vector<std::string> extents(const VolumeExport& v) {
  std::vector<Index3> lo(v.labels.size(), v.dims), hi(v.labels.size(), Index3::Constant(-1));
  std::size_t at = 0;
  for (int k = 0; k < v.dims.z(); ++k)
    for (int j = 0; j < v.dims.y(); ++j)
      for (int i = 0; i < v.dims.x(); ++i, ++at)
        if (const std::uint16_t l = v.labelMap[at]) {
          lo[l - 1u] = lo[l - 1u].cwiseMin(Index3(i, j, k));
          hi[l - 1u] = hi[l - 1u].cwiseMax(Index3(i, j, k));
        }
  std::vector<std::string> out;
  for (std::size_t l = 0; l < v.labels.size(); ++l)
    out.push_back(hi[l].x() < 0 ? std::string("0 -1 0 -1 0 -1")  // Slicer's empty extent
                                : std::to_string(lo[l].x()) + " " + std::to_string(hi[l].x()) + " " + std::to_string(lo[l].y()) + " " +
                                      std::to_string(hi[l].y()) + " " + std::to_string(lo[l].z()) + " " + std::to_string(hi[l].z()));
  return out;
}

io::NrrdVolume latticeNrrd(const VolumeExport& v) {
  io::NrrdVolume n;
  n.dims = v.dims;
  n.directions = Mat3::Identity() * v.transform.voxelSize;
  n.origin = v.transform.origin;
  return n;
}

std::vector<fs::path> writeNrrd(const VolumeExport& v, const fs::path& path) {
  io::NrrdVolume labels = latticeNrrd(v);
  const bool wide = v.labels.size() > 255;
  labels.type = wide ? io::NrrdVolume::Type::UInt16 : io::NrrdVolume::Type::UInt8;
  labels.data.resize(v.voxelCount() * (wide ? 2 : 1));
  if (wide) std::memcpy(labels.data.data(), v.labelMap.data(), labels.data.size());
  else std::transform(v.labelMap.begin(), v.labelMap.end(), labels.data.begin(), [](std::uint16_t l) { return std::uint8_t(l); });
  // 3D Slicer's segmentation fields: a .seg.nrrd opens as a segmentation with the regions' names.
  labels.keyValues = {{"Segmentation_MasterRepresentation", "Binary labelmap"},
                      {"Segmentation_ContainedRepresentationNames", "Binary labelmap|"},
                      {"Segmentation_ReferenceImageExtentOffset", "0 0 0"}};
  const std::vector<std::string> extent = extents(v);
  for (std::size_t k = 0; k < v.labels.size(); ++k) {
    const auto& l = v.labels[k];
    const std::string s = "Segment" + std::to_string(k) + "_";
    std::string name = l.region;
    std::replace_if(name.begin(), name.end(), [](char c) { return c == ':' || c == '\n' || c == '|'; }, '_');
    char color[64];
    std::snprintf(color, sizeof color, "%.6f %.6f %.6f", l.color.r, l.color.g, l.color.b);
    labels.keyValues.insert(labels.keyValues.end(), {{s + "Color", color},
                                                     {s + "Extent", extent[k]},
                                                     {s + "ID", name},
                                                     {s + "LabelValue", std::to_string(k + 1)},
                                                     {s + "Layer", "0"},
                                                     {s + "Name", name}});
  }
  io::NrrdVolume colors = latticeNrrd(v);
  colors.components = 4;
  colors.componentKind = "RGBA-color";
  colors.data.resize(v.voxelCount() * 4);
  for (std::size_t i = 0; i < v.colors.size(); ++i)
    for (int c = 0; c < 4; ++c) colors.data[4 * i + std::size_t(c)] = std::uint8_t(v.colors[i] >> (8 * c));
  // Both files are written under temporary names first and renamed only when both are complete,
  // so a failure leaves neither half of a new pair beside an old one.
  const fs::path colorFile = colorsPath(path);
  const fs::path tmpLabels = path.parent_path() / ("." + path.filename().string() + ".part");
  const fs::path tmpColors = colorFile.parent_path() / ("." + colorFile.filename().string() + ".part");
  try {
    io::saveNrrd(tmpLabels, labels, {true});
    io::saveNrrd(tmpColors, colors, {true});
    fs::rename(tmpColors, colorFile);
    fs::rename(tmpLabels, path);
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove(tmpLabels, ec);
    fs::remove(tmpColors, ec);
    throw Error(ErrorCode::Io, "cannot write '" + path.string() + "' and '" + colorFile.string() + "': " + e.what());
  }
  return {path, colorFile};
}

std::vector<fs::path> writeVdb(const VolumeExport& v, const fs::path& path) {
  volume::ColorGrid colors(v.dims, 0u, v.transform);
  for (int k = 0; k < v.dims.z(); ++k)
    for (int j = 0; j < v.dims.y(); ++j)
      for (int i = 0; i < v.dims.x(); ++i) {
        const std::uint32_t c = v.colors[std::size_t(i) + std::size_t(v.dims.x()) * (std::size_t(j) + std::size_t(v.dims.y()) * std::size_t(k))];
        if (c) colors.set(i, j, k, c);
      }
  std::vector<io::VdbGrid> grids;
  for (std::size_t k = 0; k < v.labels.size(); ++k) grids.push_back(io::VdbGrid{v.labels[k].region, &v.distances[k]});
  io::saveVdb(path, grids, &colors);
  return {path};
}

// The options checked and the regions to export; throws what volumeExport documents.
std::vector<const Region*> exportedRegions(const Model& model, const VolumeExportOptions& o) {
  if (!(o.voxelSize >= 0) || !std::isfinite(o.voxelSize)) throw Error(ErrorCode::InvalidArgument, "volume export: voxel size must be >= 0, got " + std::to_string(o.voxelSize));
  if (o.maxResolution < 8 || o.maxResolution > volume::kMaxGridResolution)
    throw Error(ErrorCode::InvalidArgument, "volume export: resolution must be in [8, " + std::to_string(volume::kMaxGridResolution) + "], got " + std::to_string(o.maxResolution));
  if (o.padding < 1 || !(o.band >= 1))
    throw Error(ErrorCode::InvalidArgument, "volume export: padding and band must be >= 1, got " + std::to_string(o.padding) + " and " + std::to_string(o.band));
  std::vector<const Region*> regions;
  for (const auto& r : model.regions())
    if (exportedVolume(r)) regions.push_back(&r);
  if (regions.empty()) throw Error(ErrorCode::InvalidArgument, "volume export: no visible region has a surface or a volume");
  if (regions.size() > 65535) throw Error(ErrorCode::InvalidArgument, "volume export: more than 65535 regions");
  return regions;
}

}  // namespace

volume::GridTransform volumeLattice(const Model& model, const VolumeExportOptions& options, volume::Index3* dims) {
  VolumeExport out;
  chooseLattice(exportedRegions(model, options), options, out);
  if (dims) *dims = out.dims;
  return out.transform;
}

VolumeExport volumeExport(const Model& model, const VolumeExportOptions& o) {
  const std::vector<const Region*> regions = exportedRegions(model, o);
  VolumeExport out;
  chooseLattice(regions, o, out);
  out.labelMap.assign(out.voxelCount(), 0);
  out.colors.assign(out.voxelCount(), 0);
  std::vector<double> ownerVolume(out.voxelCount(), std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < regions.size(); ++k) {
    reportProgress(o.progress, double(k) / double(regions.size()), "voxels of " + regions[k]->name);
    const volume::DenseField field = regionField(*regions[k], out, o.band);
    out.labels.push_back({regions[k]->name, regions[k]->material.color, 0, regionVolume(*regions[k], field)});
    labelVoxels(*regions[k], std::uint16_t(k + 1), field, ownerVolume, out);
    out.distances.push_back(volume::fromDense(field, float(o.band * out.transform.voxelSize)));
  }
  for (std::uint16_t l : out.labelMap)
    if (l) ++out.labels[l - 1u].voxels;
  reportProgress(o.progress, 1.0, "volumes");
  return out;
}

namespace {
// The format `path` asks for, refused when it is neither or this build cannot write it.
std::string volumeFormat(const fs::path& path) {
  const std::string ext = io::lowerExtension(path);
  if (ext != ".nrrd" && ext != ".vdb") throw Error(ErrorCode::InvalidArgument, "volume export: '" + path.string() + "' must end in .nrrd or .vdb");
  if (ext == ".vdb" && !io::vdbAvailable())
    throw Error(ErrorCode::Unsupported, "volume export: this build has no OpenVDB (configure with CUTAWAY_WITH_OPENVDB=ON and libopenvdb-dev installed) for '" + path.string() + "'");
  return ext;
}

// Runs `f`, its errors (but a cancel) naming `path`.
template <class F>
auto namingPath(const fs::path& path, F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    if (e.code() == ErrorCode::Cancelled) throw;
    throw Error(e.code(), "'" + path.string() + "': " + e.what());
  }
}
}  // namespace

void checkVolumeExport(const Model& model, const fs::path& path, const VolumeExportOptions& options) {
  volumeFormat(path);
  namingPath(path, [&] { return volumeLattice(model, options); });
}

std::vector<fs::path> exportVolumes(const Model& model, const fs::path& path, const VolumeExportOptions& options) {
  const std::string ext = volumeFormat(path);
  return namingPath(path, [&] {
    const VolumeExport v = volumeExport(model, options);
    return ext == ".nrrd" ? writeNrrd(v, path) : writeVdb(v, path);
  });
}

bool vdbExportAvailable() { return io::vdbAvailable(); }

}  // namespace cutaway::model
