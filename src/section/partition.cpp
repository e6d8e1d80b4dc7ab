#include "cutaway/section/partition.h"

#include <algorithm>
#include <array>
#include <cstring>

#include "cutaway/error.h"
#include "cutaway/memory.h"
#include "cutaway/parallel.h"
#include "cutaway/sketch/sketch_volume.h"
#include "cutaway/volume/brick_update.h"
#include "cutaway/volume/surface_extraction.h"

namespace cutaway::section {

using volume::Index3;
using volume::ScalarGrid;

namespace {
float partitionBand(const ScalarGrid& v) { return v.background() > 0 ? v.background() : float(3 * v.transform().voxelSize); }
}  // namespace

bool outsideBrick(const ScalarGrid& v, std::size_t b) { return v.brickUniform(b) && v.brickValue(b) >= partitionBand(v); }

std::pair<ScalarGrid, ScalarGrid> splitVolume(const ScalarGrid& v, const volume::DenseField& field) {
  if (v.dims() != field.dims || !(v.transform() == field.transform))
    throw Error(ErrorCode::InvalidArgument, "the dividing field is not on the region's grid");
  const float band = partitionBand(v);
  // Both parts start as copies of the region (bricks shared); a brick the field leaves as it
  // was stays shared, so the region's extraction cache still holds for it.
  ScalarGrid a = v, b = v;
  const double h = v.transform().voxelSize;
  // A field value of exactly 0 would put marching-cubes vertices of several edges on one voxel
  // center (a pinch); it counts as a hair outside the first part, inside the second.
  const float hair = float(1e-6 * h);
  constexpr int n = ScalarGrid::kBrickSize;
  const Index3 last = v.dims() - Index3::Ones();
  parallelFor(v.brickCount(), [&](std::size_t brick) {
    if (outsideBrick(v, brick)) return;  // outside: outside in both
    const Index3 base = v.brickCoord(brick) * n;
    const auto* data = v.brickData(brick);
    const float uniform = v.brickValue(brick);
    std::array<float, ScalarGrid::kBrickVoxels> inA, inB;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j) {
        // A border brick's voxels past the grid read its border.
        const Index3 row = Index3(base.x(), base.y() + j, base.z() + k).cwiseMin(last);
        const float* d = &field.values[field.index(row.x(), row.y(), row.z())];
        for (int i = 0; i < n; ++i) {
          const int o = ScalarGrid::voxelOffset(i, j, k);
          const float p = data ? (*data)[std::size_t(o)] : uniform;
          float f = d[std::min(i, last.x() - base.x())];
          if (f == 0) f = hair;
          inA[std::size_t(o)] = std::clamp(std::max(p, f), -band, band);
          inB[std::size_t(o)] = std::clamp(std::max(p, -f), -band, band);
        }
      }
    // Each task writes only its own brick's slot in each grid.
    volume::storeBrick(a, brick, inA);
    volume::storeBrick(b, brick, inB);
  }, 16);
  return {std::move(a), std::move(b)};
}

namespace {

// Vertex welding by bit-identical position: an open-addressing table (linear probing, power of
// two slots) of indices into the welded positions, 4 bytes a slot, mapped in one call; not
// std::unordered_map, whose node per vertex costs an allocation and a page each.
class PositionIndex {
 public:
  PositionIndex(std::size_t expected, const std::vector<Vec3>& positions) : mPositions(positions) {
    std::size_t n = 16;
    while (n < 2 * expected) n *= 2;
    resizePrefaulted(mSlots, n);
    std::fill(mSlots.begin(), mSlots.end(), kEmpty);
    mMask = n - 1;
  }
  /// The index of p's first occurrence, or `next` (recorded for p, which the caller then
  /// appends to the positions) when p is new.
  std::uint32_t find(const Vec3& p, std::uint32_t next) {
    std::uint64_t k[3];
    std::memcpy(k, p.data(), sizeof k);
    std::size_t h = std::size_t((k[0] * 0x9E3779B97F4A7C15ull) ^ (k[1] * 0xC2B2AE3D27D4EB4Full) ^ (k[2] * 0x165667B19E3779F9ull));
    h ^= h >> 29;
    for (std::size_t i = h & mMask;; i = (i + 1) & mMask) {
      const std::uint32_t s = mSlots[i];
      if (s == kEmpty) {
        mSlots[i] = next;
        return next;
      }
      if (std::memcmp(mPositions[s].data(), k, sizeof k) == 0) return s;
    }
  }

 private:
  static constexpr std::uint32_t kEmpty = ~std::uint32_t(0);
  const std::vector<Vec3>& mPositions;
  std::vector<std::uint32_t> mSlots;
  std::size_t mMask = 0;
};

}  // namespace

void smoothTogether(std::vector<geometry::Mesh*> meshes, int iterations) {
  // One mesh of all, vertices at equal positions merged; each input vertex's index in it.
  std::size_t vertices = 0, triangles = 0;
  for (const auto* m : meshes) vertices += m->positions.size(), triangles += m->triangles.size();
  geometry::Mesh all;
  all.positions.reserve(vertices);
  all.triangles.reserve(triangles);
  prefault(all.positions.data(), vertices * sizeof(Vec3));
  prefault(all.triangles.data(), triangles * sizeof(Tri));
  PositionIndex index(vertices, all.positions);
  std::vector<std::vector<std::uint32_t>> map(meshes.size());
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const geometry::Mesh& mesh = *meshes[m];
    map[m].resize(mesh.positions.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      const std::uint32_t next = std::uint32_t(all.positions.size());
      const std::uint32_t id = index.find(mesh.positions[v], next);
      if (id == next) all.positions.push_back(mesh.positions[v]);
      map[m][v] = id;
    }
    for (const Tri& t : mesh.triangles) all.triangles.push_back({map[m][t[0]], map[m][t[1]], map[m][t[2]]});
  }
  volume::taubinSmooth(all, iterations);
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    geometry::Mesh& mesh = *meshes[m];
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) mesh.positions[v] = all.positions[map[m][v]];
    mesh.computeNormals();
  }
}

namespace {

// The grid with values of exactly 0 moved a hair outside: a split plane through voxel centers
// leaves zeros there, which would put marching-cubes vertices of several edges on one point (a
// pinch). Bricks without a zero stay shared.
ScalarGrid withoutExactZeros(ScalarGrid g) {
  const float hair = float(1e-6 * g.transform().voxelSize);
  parallelFor(g.brickCount(), [&](std::size_t b) {
    if (g.brickUniform(b) && g.brickValue(b) != 0) return;
    volume::rewriteBrickAt(g, b, [&](const Index3&, float v) { return v == 0 ? hair : v; });
  }, 64);
  return g;
}

}  // namespace

void rebuildPartition(model::Model& model, const std::vector<std::string>& names, int smoothIterations) {
  std::vector<std::string> withVolume;
  for (const auto& n : names)
    if (model.region(n).volume) withVolume.push_back(n);
  std::vector<geometry::Mesh> meshes(withVolume.size());
  std::vector<std::shared_ptr<volume::SurfaceCache>> caches(withVolume.size());
  for (std::size_t i = 0; i < withVolume.size(); ++i) {
    const model::Region& r = model.region(withVolume[i]);
    const auto previous = r.derived.get<volume::SurfaceCache>();
    caches[i] = previous ? std::make_shared<volume::SurfaceCache>(*previous) : std::make_shared<volume::SurfaceCache>();
    meshes[i] = volume::extractSurface(withoutExactZeros(sketch::activeVolume(r)), {}, caches[i].get());
  }
  std::vector<geometry::Mesh*> pointers;
  for (auto& m : meshes) pointers.push_back(&m);
  smoothTogether(pointers, smoothIterations);
  for (std::size_t i = 0; i < withVolume.size(); ++i) {
    model::Region& r = model.region(withVolume[i]);
    r.surface = std::make_shared<const geometry::Mesh>(std::move(meshes[i]));
    r.derived.set<volume::SurfaceCache>(std::move(caches[i]));
    r.derived.set<model::GhostSurface>(r.deactivatedParts.empty() ? nullptr
                                                                  : std::make_shared<const model::GhostSurface>(model::GhostSurface{sketch::sketchSurface(*r.volume, smoothIterations)}));
  }
}

std::vector<std::string> partitionOf(const model::Model& model, const std::string& name) {
  const model::Region& r = model.region(name);
  std::vector<std::string> out;
  if (!r.volume) return {name};
  for (const auto& o : model.regions())
    if (o.volume && o.volume->dims() == r.volume->dims() && o.volume->transform() == r.volume->transform()) out.push_back(o.name);
  return out;
}

}  // namespace cutaway::section
