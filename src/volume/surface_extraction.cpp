#include "cutaway/volume/surface_extraction.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <memory>
#include <numeric>
#include <unordered_map>

#include "cutaway/parallel.h"
#include "cutaway/volume/brick_update.h"

namespace cutaway::volume {

namespace {

// Cube corners: bit 0 = +x, bit 1 = +y, bit 2 = +z. Edges: 0-3 along x, 4-7 along y, 8-11 along z.
constexpr int kEdgeCorners[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3}, {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
// Faces, corners counter-clockwise seen from outside the cube.
constexpr int kFaces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};

int edgeBetween(int a, int b) {
  for (int e = 0; e < 12; ++e)
    if ((kEdgeCorners[e][0] == a && kEdgeCorners[e][1] == b) || (kEdgeCorners[e][0] == b && kEdgeCorners[e][1] == a)) return e;
  return -1;
}

// For each of the 256 inside/outside patterns, the triangles (as cube edge indices). Built from
// the faces: walking each face counter-clockwise, a segment starts where the boundary enters an
// inside corner and ends where it next leaves one, so an ambiguous face separates its inside
// corners and both cells sharing a face draw the same segments, in opposite directions.
struct CaseTable {
  std::array<std::vector<std::array<std::uint8_t, 3>>, 256> triangles;
  CaseTable() {
    for (int c = 0; c < 256; ++c) {
      int next[12];
      std::fill(std::begin(next), std::end(next), -1);
      for (const auto& f : kFaces) {
        auto inside = [&](int k) { return (c >> f[k & 3]) & 1; };
        int start = -1;
        // Begin after an inside corner so no segment wraps around the loop's start.
        int first = 0;
        while (first < 4 && !(inside(first) && !inside(first + 1))) ++first;
        if (first == 4) continue;  // the face is all inside or all outside
        for (int s = 1; s <= 4; ++s) {
          const int k = (first + s) & 3, kn = (k + 1) & 3;
          const int e = edgeBetween(f[k], f[kn]);
          if (!inside(k) && inside(kn)) start = e;
          else if (inside(k) && !inside(kn) && start >= 0) {
            next[start] = e;
            start = -1;
          }
        }
      }
      bool used[12] = {};
      for (int e = 0; e < 12; ++e) {
        if (next[e] < 0 || used[e]) continue;
        std::vector<int> loop;
        for (int x = e; !used[x]; x = next[x]) {
          used[x] = true;
          loop.push_back(x);
        }
        for (std::size_t k = 1; k + 1 < loop.size(); ++k)
          triangles[std::size_t(c)].push_back({std::uint8_t(loop[0]), std::uint8_t(loop[k]), std::uint8_t(loop[k + 1])});
      }
    }
  }
};

const CaseTable& caseTable() {
  static const CaseTable table;
  return table;
}

constexpr int kBlock = ScalarGrid::kBrickSize;  // cells per block side, matching the grid's bricks

}  // namespace

namespace detail {
struct BlockMesh {
  std::vector<std::uint64_t> keys;  // global edge key per local vertex
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
};
}  // namespace detail

namespace {
using BlockOutput = detail::BlockMesh;
}  // namespace

geometry::Mesh extractSurface(const ScalarGrid& grid, const ExtractOptions& options, SurfaceCache* cache, const ProgressFn& progress) {
  const auto& table = caseTable();
  const Index3 dims = grid.dims();
  const float iso = options.iso;
  // Cells span voxels (i, i+1); with closeAtBorder they start at -1 so the background closes the surface.
  const int lo = options.closeAtBorder ? -1 : 0;
  const Index3 cells = dims + Index3::Constant(options.closeAtBorder ? 1 : -1);
  if ((cells.array() <= 0).any()) return {};
  const Index3 blocks = (cells.array() + (kBlock - 1)) / kBlock;
  const std::size_t blockCount = std::size_t(blocks.prod());
  const std::int64_t sx = dims.x() + 2, sy = dims.y() + 2;
  auto edgeKey = [&](int i, int j, int k, int axis) {
    return std::uint64_t(((std::int64_t(k) + 1) * sy + (j + 1)) * sx + (i + 1)) * 3 + std::uint64_t(axis);
  };
  const bool outsideBg = !(grid.background() < iso);
  // A block is empty when every brick its corners read is uniform on one side of iso.
  auto blockEmpty = [&](const Index3& c0) {
    int side = -1;  // of the bricks under the voxel corners c0 .. c0+kBlock
    const bool oneSide = allBricksIn(grid, c0, c0 + Index3::Constant(kBlock), [&](std::size_t b) {
      if (!grid.brickUniform(b)) return false;
      const int s = grid.brickValue(b) < iso ? 0 : 1;
      if (side >= 0 && s != side) return false;
      side = s;
      return true;
    });
    if (!oneSide) return false;
    // Corners outside the grid read the background.
    const bool touchesBorder = (c0.array() < 0).any() || (c0.array() + kBlock >= dims.array()).any();
    if (touchesBorder) {
      const int s = outsideBg ? 1 : 0;
      if (side >= 0 && s != side) return false;
    }
    return true;
  };
  // Which bricks differ from the cached extraction's grid (all of them without a valid cache).
  const bool reuse = cache && cache->mDims == dims && cache->mTransform == grid.transform() && cache->mIso == iso &&
                     cache->mClose == options.closeAtBorder && cache->mBackground == grid.background() &&
                     cache->mBlocks.size() == blockCount;
  std::vector<char> brickChanged(grid.brickCount(), 1);
  if (reuse)
    for (std::size_t b = 0; b < grid.brickCount(); ++b) {
      const auto* now = grid.brickData(b);
      brickChanged[b] = now != cache->mBricks[b].get() || (!now && grid.brickValue(b) != cache->mUniform[b]);
    }
  // A block reads the voxels from its first cell corner to kBlock past it: bricks bc-1 .. bc+1.
  auto blockDirty = [&](const Index3& c0) {
    return !allBricksIn(grid, c0, c0 + Index3::Constant(kBlock), [&](std::size_t b) { return !brickChanged[b]; });
  };
  std::vector<std::shared_ptr<const BlockOutput>> out(blockCount);
  std::atomic<std::size_t> extracted{0};
  parallelFor(blockCount, [&](std::size_t b) {
    const Index3 bc(int(b % std::size_t(blocks.x())), int((b / std::size_t(blocks.x())) % std::size_t(blocks.y())),
                    int(b / (std::size_t(blocks.x()) * std::size_t(blocks.y()))));
    const Index3 c0 = bc * kBlock + Index3::Constant(lo);
    if (reuse && !blockDirty(c0)) {
      out[b] = cache->mBlocks[b];
      return;
    }
    if (blockEmpty(c0)) return;
    ++extracted;
    // Load the block's (kBlock+1)^3 corner values once.
    constexpr int n = kBlock + 1;
    float v[n][n][n];
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) v[z][y][x] = grid.get(c0.x() + x, c0.y() + y, c0.z() + z);
    auto result = std::make_shared<BlockOutput>();
    BlockOutput& o = *result;
    std::unordered_map<std::uint64_t, std::uint32_t> local;
    const Index3 end = (c0 + Index3::Constant(kBlock)).cwiseMin(Index3(lo, lo, lo) + cells);
    for (int z = c0.z(); z < end.z(); ++z)
      for (int y = c0.y(); y < end.y(); ++y)
        for (int x = c0.x(); x < end.x(); ++x) {
          const int lx = x - c0.x(), ly = y - c0.y(), lz = z - c0.z();
          float corner[8];
          int pattern = 0;
          for (int q = 0; q < 8; ++q) {
            corner[q] = v[lz + ((q >> 2) & 1)][ly + ((q >> 1) & 1)][lx + (q & 1)];
            if (corner[q] < iso) pattern |= 1 << q;
          }
          if (pattern == 0 || pattern == 255) continue;
          for (const auto& t : table.triangles[std::size_t(pattern)]) {
            Tri tri{};
            for (int k = 0; k < 3; ++k) {
              const int e = t[std::size_t(k)];
              const int a = kEdgeCorners[e][0], c = kEdgeCorners[e][1];
              const int axis = e / 4;
              const std::uint64_t key = edgeKey(x + (a & 1), y + ((a >> 1) & 1), z + ((a >> 2) & 1), axis);
              auto [it, inserted] = local.emplace(key, std::uint32_t(o.positions.size()));
              if (inserted) {
                const float fa = corner[a], fc = corner[c];
                const double s = std::clamp(double(iso - fa) / double(fc - fa), 0.0, 1.0);
                const Vec3 pa(x + (a & 1), y + ((a >> 1) & 1), z + ((a >> 2) & 1));
                const Vec3 pc(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1));
                o.positions.push_back(grid.transform().toWorld(pa + s * (pc - pa)));
                o.keys.push_back(key);
              }
              tri[std::size_t(k)] = it->second;
            }
            o.triangles.push_back(tri);
          }
        }
    if (!o.triangles.empty()) out[b] = std::move(result);
  }, 4);
  if (cache) {
    cache->mDims = dims;
    cache->mTransform = grid.transform();
    cache->mIso = iso;
    cache->mClose = options.closeAtBorder;
    cache->mBackground = grid.background();
    cache->mBricks.resize(grid.brickCount());
    cache->mUniform.resize(grid.brickCount());
    for (std::size_t b = 0; b < grid.brickCount(); ++b) {
      cache->mBricks[b] = grid.brickStorage(b);
      cache->mUniform[b] = grid.brickValue(b);
    }
    cache->mBlocks = out;
    cache->mExtracted = extracted;
  }
  reportProgress(progress, 0.8, "extract surface");
  // Merge blocks: vertices on block borders are shared through their global edge keys.
  geometry::Mesh mesh;
  std::size_t totalV = 0, totalT = 0;
  for (const auto& o : out) {
    if (!o) continue;
    totalV += o->positions.size();
    totalT += o->triangles.size();
  }
  mesh.positions.reserve(totalV);
  mesh.triangles.reserve(totalT);
  std::unordered_map<std::uint64_t, std::uint32_t> global;
  global.reserve(totalV / 4 + 16);
  std::vector<std::uint32_t> remap;
  for (const auto& block : out) {
    if (!block) continue;
    const BlockOutput& o = *block;
    remap.resize(o.positions.size());
    for (std::size_t i = 0; i < o.positions.size(); ++i) {
      auto [it, inserted] = global.emplace(o.keys[i], std::uint32_t(mesh.positions.size()));
      if (inserted) mesh.positions.push_back(o.positions[i]);
      remap[i] = it->second;
    }
    for (const auto& t : o.triangles) mesh.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
  }
  reportProgress(progress, 1.0, "extract surface");
  return mesh;
}

void taubinSmooth(geometry::Mesh& mesh, int iterations, double lambda, double mu) {
  const std::size_t nv = mesh.positions.size();
  if (nv == 0 || iterations <= 0) return;
  // Neighbours as a compressed adjacency list: each corner contributes its two triangle
  // neighbours, then each vertex's short list is deduplicated in place.
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (const auto& t : mesh.triangles)
    for (auto v : t) start[v + 1] += 2;
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> adj(start.back()), fill(start.begin(), start.end() - 1);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = t[k];
      adj[fill[v]++] = t[(k + 1) % 3];
      adj[fill[v]++] = t[(k + 2) % 3];
    }
  std::vector<std::uint32_t> count(nv);
  parallelFor(nv, [&](std::size_t v) {
    auto b = adj.begin() + start[v], e = adj.begin() + start[v + 1];
    std::sort(b, e);
    count[v] = std::uint32_t(std::unique(b, e) - b);
  }, 4096);
  std::vector<Vec3> next(nv);
  auto step = [&](double factor) {
    parallelFor(nv, [&](std::size_t v) {
      const std::uint32_t b = start[v], e = start[v] + count[v];
      if (b == e) {
        next[v] = mesh.positions[v];
        return;
      }
      Vec3 avg = Vec3::Zero();
      for (std::uint32_t k = b; k < e; ++k) avg += mesh.positions[adj[k]];
      avg /= double(e - b);
      next[v] = mesh.positions[v] + factor * (avg - mesh.positions[v]);
    }, 4096);
    mesh.positions.swap(next);
  };
  for (int i = 0; i < iterations; ++i) {
    step(lambda);
    step(mu);
  }
}

}  // namespace cutaway::volume
