#include "cutaway/section/partition.h"

#include <algorithm>
#include <cstring>
#include <unordered_map>

#include "cutaway/error.h"
#include "cutaway/parallel.h"
#include "cutaway/sketch/sketch_volume.h"
#include "cutaway/volume/surface_extraction.h"

namespace cutaway::section {

using volume::Index3;
using volume::ScalarGrid;

std::pair<ScalarGrid, ScalarGrid> splitVolume(const ScalarGrid& v, const volume::DenseField& field) {
  if (v.dims() != field.dims || !(v.transform() == field.transform))
    throw Error(ErrorCode::InvalidArgument, "the dividing field is not on the region's grid");
  const float band = v.background() > 0 ? v.background() : float(3 * v.transform().voxelSize);
  ScalarGrid a(v.dims(), band, v.transform()), b(v.dims(), band, v.transform());
  constexpr int n = ScalarGrid::kBrickSize;
  parallelFor(v.brickCount(), [&](std::size_t brick) {
    // Outside the region both parts are outside: nothing to write.
    if (v.brickUniform(brick) && v.brickValue(brick) >= band) return;
    const Index3 base = v.brickCoord(brick) * n;
    ScalarGrid::Brick va, vb;
    bool sameA = true, sameB = true;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const Index3 q = (base + Index3(i, j, k)).cwiseMin(v.dims() - Index3::Ones());
          const float p = v.get(q.x(), q.y(), q.z()), d = field.at(q.x(), q.y(), q.z());
          const int o = ScalarGrid::voxelOffset(i, j, k);
          va[std::size_t(o)] = std::clamp(std::max(p, d), -band, band);
          vb[std::size_t(o)] = std::clamp(std::max(p, -d), -band, band);
          sameA = sameA && va[std::size_t(o)] == va[0];
          sameB = sameB && vb[std::size_t(o)] == vb[0];
        }
    // Each task writes only its own brick's slot in each grid.
    if (sameA) a.setBrickUniform(brick, va[0]);
    else std::copy(va.begin(), va.end(), a.writableBrick(brick).begin());
    if (sameB) b.setBrickUniform(brick, vb[0]);
    else std::copy(vb.begin(), vb.end(), b.writableBrick(brick).begin());
  }, 16);
  return {std::move(a), std::move(b)};
}

namespace {

struct PositionKey {
  std::uint64_t x, y, z;
  bool operator==(const PositionKey&) const = default;
};
struct PositionHash {
  std::size_t operator()(const PositionKey& k) const { return std::size_t((k.x * 0x9E3779B97F4A7C15ull) ^ (k.y * 0xC2B2AE3D27D4EB4Full) ^ (k.z + (k.x >> 7))); }
};
PositionKey keyOf(const Vec3& p) {
  PositionKey k;
  std::memcpy(&k.x, &p.x(), 8);
  std::memcpy(&k.y, &p.y(), 8);
  std::memcpy(&k.z, &p.z(), 8);
  return k;
}

}  // namespace

void smoothTogether(std::vector<geometry::Mesh*> meshes, int iterations) {
  // One mesh of all, vertices at equal positions merged; each input vertex's index in it.
  geometry::Mesh all;
  std::unordered_map<PositionKey, std::uint32_t, PositionHash> index;
  std::vector<std::vector<std::uint32_t>> map(meshes.size());
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const geometry::Mesh& mesh = *meshes[m];
    map[m].resize(mesh.positions.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      auto [it, added] = index.try_emplace(keyOf(mesh.positions[v]), std::uint32_t(all.positions.size()));
      if (added) all.positions.push_back(mesh.positions[v]);
      map[m][v] = it->second;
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
    meshes[i] = volume::extractSurface(sketch::activeVolume(r), {}, caches[i].get());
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
