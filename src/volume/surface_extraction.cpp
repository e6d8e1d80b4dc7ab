#include "cutaway/volume/surface_extraction.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <memory>
#include <numeric>
#include <string>
#include <unordered_map>

#include "cutaway/error.h"
#include "cutaway/memory.h"
#include "cutaway/parallel.h"
#include "cutaway/volume/brick_update.h"

namespace cutaway::volume {

namespace {

// The merge's vertex table: each edge key's vertex index, by open addressing (linear probing,
// power of two slots, mapped in one call); std::unordered_map spent an allocation per vertex.
class EdgeKeyIndex {
 public:
  explicit EdgeKeyIndex(std::size_t expected) {
    std::size_t n = 16;
    while (n < 2 * expected) n *= 2;
    resizePrefaulted(mSlots, n);
    std::fill(mSlots.begin(), mSlots.end(), Slot{0, kEmpty});
    mMask = n - 1;
  }
  /// The vertex of `key`, or `next` (recorded for it) when the key is new.
  std::uint32_t find(std::uint64_t key, std::uint32_t next) {
    for (std::size_t i = std::size_t((key * 0x9E3779B97F4A7C15ull) >> 20) & mMask;; i = (i + 1) & mMask) {
      Slot& s = mSlots[i];
      if (s.index == kEmpty) {
        s = Slot{key, next};
        return next;
      }
      if (s.key == key) return s.index;
    }
  }

 private:
  static constexpr std::uint32_t kEmpty = ~std::uint32_t(0);
  struct Slot {
    std::uint64_t key;
    std::uint32_t index;
  };
  std::vector<Slot> mSlots;
  std::size_t mMask = 0;
};

}  // namespace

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

// Whether cube edges a and b lie on a common face of the cube.
bool shareFace(int a, int b) {
  for (const auto& f : kFaces)
    for (int k = 0; k < 4; ++k)
      for (int m = 0; m < 4; ++m)
        if (edgeBetween(f[k], f[(k + 1) & 3]) == a && edgeBetween(f[m], f[(m + 1) & 3]) == b) return true;
  return false;
}

// The loop vertex to fan a loop's triangles from: the first whose diagonals join no two vertices
// on one cube face. A loop that holds both segments of an ambiguous face (a tunnel through the
// cell) would otherwise get a diagonal across that face, and when the neighbouring cell's loop
// does the same the edge is in four triangles (seen at examples/owada2008-fig3 at resolution 96).
// The loop starts at its lowest edge, which is kept where it is an apex; npos when no vertex is
// (a loop through several joined ambiguous faces): that loop is fanned from a vertex of its own
// at its center.
std::size_t fanApex(const std::vector<int>& loop) {
  const std::size_t n = loop.size();
  std::size_t best = std::size_t(-1);
  for (std::size_t s = 0; s < n; ++s) {
    bool ok = true;
    for (std::size_t k = 2; k + 1 < n && ok; ++k) ok = !shareFace(loop[s], loop[(s + k) % n]);
    // The lowest edge index: the same vertex whichever way the loop runs (a negated field
    // runs it the other way and must draw the same triangles).
    if (ok && (best == std::size_t(-1) || loop[s] < loop[best])) best = s;
  }
  return best;
}

// For each of the 256 inside/outside patterns and each way of resolving its ambiguous faces
// (those whose inside corners are diagonal), the triangles as cube edge indices. Built from the
// faces: walking each face counter-clockwise, a segment starts where the boundary enters an
// inside corner and ends where it next leaves one (the face separates its inside corners), or,
// on an ambiguous face whose inside corners the surface connects, where it last left one. Both
// cells sharing a face resolve it from the same four values (extractBlock's asymptotic
// decider), so they draw the same segments, in opposite directions.
struct CaseTable {
  /// Corner indices 0-11 are cube edges; kCenter + j is the center of loop centers[j] (the
  /// mean of its edge vertices), a vertex of the cell's own.
  static constexpr std::uint8_t kCenter = 12;
  struct Case {
    std::vector<std::array<std::uint8_t, 3>> triangles;
    std::vector<std::vector<std::uint8_t>> centers;
  };
  /// cases[pattern * 64 + connect]: bit f of `connect` set for each ambiguous face f (of
  /// ambiguous[pattern]) whose inside corners the surface connects.
  std::vector<Case> cases = std::vector<Case>(256 * 64);
  std::array<std::uint8_t, 256> ambiguous{};

  CaseTable() {
    for (int c = 0; c < 256; ++c) {
      for (int fi = 0; fi < 6; ++fi) {
        const auto& f = kFaces[fi];
        auto inside = [&](int k) { return (c >> f[k]) & 1; };
        if (inside(0) == inside(2) && inside(1) == inside(3) && inside(0) != inside(1)) ambiguous[std::size_t(c)] |= std::uint8_t(1 << fi);
      }
      for (int connect = 0; connect < 64; ++connect)
        if ((connect & ~ambiguous[std::size_t(c)]) == 0) cases[std::size_t(c * 64 + connect)] = build(c, connect);
    }
  }

  static Case build(int c, int connect) {
    int next[12];
    std::fill(std::begin(next), std::end(next), -1);
    for (int fi = 0; fi < 6; ++fi) {
      const auto& f = kFaces[fi];
      auto inside = [&](int k) { return (c >> f[k & 3]) & 1; };
      // Begin after an inside corner so no segment wraps around the loop's start.
      int first = 0;
      while (first < 4 && !(inside(first) && !inside(first + 1))) ++first;
      if (first == 4) continue;  // the face is all inside or all outside
      int start = -1, lastExit = edgeBetween(f[first], f[(first + 1) & 3]);
      const bool joined = (connect >> fi) & 1;
      for (int s = 1; s <= 4; ++s) {
        const int k = (first + s) & 3, kn = (k + 1) & 3;
        const int e = edgeBetween(f[k], f[kn]);
        if (!inside(k) && inside(kn)) {
          if (joined) next[e] = lastExit;  // around the outside corner before it
          else start = e;
        } else if (inside(k) && !inside(kn)) {
          lastExit = e;
          if (!joined && start >= 0) {
            next[start] = e;
            start = -1;
          }
        }
      }
    }
    Case out;
    bool used[12] = {};
    for (int e = 0; e < 12; ++e) {
      if (next[e] < 0 || used[e]) continue;
      std::vector<int> loop;
      for (int x = e; !used[x]; x = next[x]) {
        used[x] = true;
        loop.push_back(x);
      }
      const std::size_t apex = fanApex(loop);
      if (apex == std::size_t(-1)) {
        const auto center = std::uint8_t(kCenter + out.centers.size());
        out.centers.emplace_back(loop.begin(), loop.end());
        std::sort(out.centers.back().begin(), out.centers.back().end());  // summed in one order whichever way the loop runs
        for (std::size_t k = 0; k < loop.size(); ++k)
          out.triangles.push_back({center, std::uint8_t(loop[k]), std::uint8_t(loop[(k + 1) % loop.size()])});
        continue;
      }
      std::rotate(loop.begin(), loop.begin() + std::ptrdiff_t(apex), loop.end());
      for (std::size_t k = 1; k + 1 < loop.size(); ++k) out.triangles.push_back({std::uint8_t(loop[0]), std::uint8_t(loop[k]), std::uint8_t(loop[k + 1])});
    }
    return out;
  }
};

// The asymptotic decider (Nielson and Hamann 1991) for ambiguous face f of a cell with corner
// values `corner` (iso subtracted): the bilinear interpolant's saddle lies inside, joining the
// face's inside corners, when the product of the inside diagonal's values exceeds the outside
// one's. Symmetric in the face's corners, so both cells sharing the face agree; and for the
// negated field the answer flips, so complementary parts of a partition draw the same
// triangles. A tie (values clamped to a band, a ±1 grid) joins the inside corners when the
// face's lowest corner is inside: that too both cells see alike (the lowest cube corner index
// of a face is its lowest voxel) and negation flips.
bool joinsInsideCorners(const double* corner, int f, int pattern) {
  const auto& q = kFaces[f];
  const double p02 = corner[q[0]] * corner[q[2]], p13 = corner[q[1]] * corner[q[3]];
  const bool zeroInside = (pattern >> q[0]) & 1;
  if (p02 == p13) return (pattern >> *std::min_element(q, q + 4)) & 1;
  return zeroInside ? p02 > p13 : p13 > p02;
}

const CaseTable& caseTable() {
  static const CaseTable table;
  return table;
}

constexpr int kBlock = ScalarGrid::kBrickSize;  // cells per block side, matching the grid's bricks

}  // namespace

namespace detail {
// The key of a vertex no other block shares (inside the block, or a loop's center).
inline constexpr std::uint64_t kInterior = ~std::uint64_t(0);

struct BlockMesh {
  std::vector<std::uint64_t> keys;  // global edge key per local vertex, kInterior where no other block has it
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
};
}  // namespace detail

namespace detail {

// The steps of extractSurface(). A struct, so that they may read and write SurfaceCache.
struct Extraction {
  // Cells span voxels (i, i+1); with closeAtBorder they start at -1 so the background closes
  // the surface. Blocks of kBlock^3 cells are extracted independently.
  struct Layout {
    Index3 dims, cells, blocks;
    int lo = 0;
    std::size_t blockCount = 0;
    float iso = 0;
    bool closeAtBorder = true;

    bool empty() const { return (cells.array() <= 0).any(); }
    // The first cell corner of block b.
    Index3 blockOrigin(std::size_t b) const {
      const Index3 bc(int(b % std::size_t(blocks.x())), int((b / std::size_t(blocks.x())) % std::size_t(blocks.y())),
                      int(b / (std::size_t(blocks.x()) * std::size_t(blocks.y()))));
      return bc * kBlock + Index3::Constant(lo);
    }
    // A global id of the grid edge from corner (i, j, k) along axis, shared by neighbouring blocks.
    std::uint64_t edgeKey(int i, int j, int k, int axis) const {
      const std::int64_t sx = dims.x() + 2, sy = dims.y() + 2;
      return std::uint64_t(((std::int64_t(k) + 1) * sy + (j + 1)) * sx + (i + 1)) * 3 + std::uint64_t(axis);
    }
  };

  static Layout layout(const ScalarGrid& grid, const ExtractOptions& options) {
    Layout l;
    l.dims = grid.dims();
    l.iso = options.iso;
    l.closeAtBorder = options.closeAtBorder;
    l.lo = options.closeAtBorder ? -1 : 0;
    l.cells = l.dims + Index3::Constant(options.closeAtBorder ? 1 : -1);
    l.blocks = (l.cells.array() + (kBlock - 1)) / kBlock;
    l.blockCount = l.empty() ? 0 : std::size_t(l.blocks.prod());
    return l;
  }

  // The cache describes an extraction of this grid's shape and settings.
  static bool cacheMatches(const SurfaceCache* cache, const ScalarGrid& grid, const Layout& l) {
    return cache && cache->mDims == l.dims && cache->mTransform == grid.transform() && cache->mIso == l.iso &&
           cache->mClose == l.closeAtBorder && cache->mBackground == grid.background() && cache->mBlocks.size() == l.blockCount;
  }

  // Which bricks differ from the cached extraction's grid (all of them without a cache).
  static std::vector<char> changedBricks(const ScalarGrid& grid, const SurfaceCache* cache) {
    std::vector<char> changed(grid.brickCount(), 1);
    if (cache)
      for (std::size_t b = 0; b < grid.brickCount(); ++b) {
        const auto* now = grid.brickData(b);
        changed[b] = now != cache->mBricks[b].get() || (!now && grid.brickValue(b) != cache->mUniform[b]);
      }
    return changed;
  }

  // A block reads the voxels from its first cell corner to kBlock past it.
  static bool blockDirty(const ScalarGrid& grid, const std::vector<char>& changed, const Index3& c0) {
    return !allBricksIn(grid, c0, c0 + Index3::Constant(kBlock), [&](std::size_t b) { return !changed[b]; });
  }

  // A block is empty when every brick its corners read is uniform on one side of iso.
  static bool blockEmpty(const ScalarGrid& grid, const Layout& l, const Index3& c0) {
    int side = -1;  // of the bricks under the voxel corners c0 .. c0+kBlock
    const bool oneSide = allBricksIn(grid, c0, c0 + Index3::Constant(kBlock), [&](std::size_t b) {
      if (!grid.brickUniform(b)) return false;
      const int s = grid.brickValue(b) < l.iso ? 0 : 1;
      if (side >= 0 && s != side) return false;
      side = s;
      return true;
    });
    if (!oneSide) return false;
    // Corners outside the grid read the background.
    const bool touchesBorder = (c0.array() < 0).any() || (c0.array() + kBlock >= l.dims.array()).any();
    if (touchesBorder) {
      const int s = !(grid.background() < l.iso) ? 1 : 0;
      if (side >= 0 && s != side) return false;
    }
    return true;
  }

  // Marching cubes over one block's cells; null when the block has no triangles.
  static std::shared_ptr<const BlockMesh> extractBlock(const ScalarGrid& grid, const Layout& l, const Index3& c0) {
    const auto& table = caseTable();
    // Load the block's (kBlock+1)^3 corner values once.
    constexpr int n = kBlock + 1;
    float v[n][n][n];
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y) grid.getRow(c0.x(), c0.y() + y, c0.z() + z, n, v[z][y]);
    auto result = std::make_shared<BlockMesh>();
    BlockMesh& o = *result;
    // Each of the block's edges' vertex, by the edge's place in the block (a flat table kept by
    // the thread and cleared after use, not a map with an allocation per vertex).
    constexpr std::uint32_t kNone = ~std::uint32_t(0);
    thread_local std::vector<std::uint32_t> local(std::size_t(n) * n * n * 3, kNone);
    thread_local std::vector<std::size_t> used;
    used.clear();
    const Index3 end = (c0 + Index3::Constant(kBlock)).cwiseMin(Index3(l.lo, l.lo, l.lo) + l.cells);
    for (int z = c0.z(); z < end.z(); ++z)
      for (int y = c0.y(); y < end.y(); ++y)
        for (int x = c0.x(); x < end.x(); ++x) {
          const int lx = x - c0.x(), ly = y - c0.y(), lz = z - c0.z();
          float corner[8];
          int pattern = 0;
          for (int q = 0; q < 8; ++q) {
            corner[q] = v[lz + ((q >> 2) & 1)][ly + ((q >> 1) & 1)][lx + (q & 1)];
            if (corner[q] < l.iso) pattern |= 1 << q;
          }
          if (pattern == 0 || pattern == 255) continue;
          int connect = 0;
          if (const int amb = table.ambiguous[std::size_t(pattern)]) {
            double rel[8];
            for (int q = 0; q < 8; ++q) rel[q] = double(corner[q]) - double(l.iso);
            for (int f = 0; f < 6; ++f)
              if (((amb >> f) & 1) && joinsInsideCorners(rel, f, pattern)) connect |= 1 << f;
          }
          const CaseTable::Case& cell = table.cases[std::size_t(pattern * 64 + connect)];
          // The vertex on cube edge e, made once per block (neighbouring cells share it).
          auto edgeVertex = [&](int e) {
            const int a = kEdgeCorners[e][0], c = kEdgeCorners[e][1];
            const int axis = e / 4;
            const std::size_t slot = std::size_t(axis) + 3 * (std::size_t(lx + (a & 1)) + n * (std::size_t(ly + ((a >> 1) & 1)) + n * std::size_t(lz + ((a >> 2) & 1))));
            if (local[slot] == kNone) {
              local[slot] = std::uint32_t(o.positions.size());
              used.push_back(slot);
              const float fa = corner[a], fc = corner[c];
              const double s = std::clamp(double(l.iso - fa) / double(fc - fa), 0.0, 1.0);
              const Vec3 pa(x + (a & 1), y + ((a >> 1) & 1), z + ((a >> 2) & 1));
              const Vec3 pc(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1));
              o.positions.push_back(grid.transform().toWorld(pa + s * (pc - pa)));
              // Shared with a neighbouring block where the edge lies on one of the block's faces.
              const int ex = lx + (a & 1), ey = ly + ((a >> 1) & 1), ez = lz + ((a >> 2) & 1);
              const bool onFace = (axis != 0 && (ex == 0 || ex == kBlock)) || (axis != 1 && (ey == 0 || ey == kBlock)) || (axis != 2 && (ez == 0 || ez == kBlock));
              o.keys.push_back(onFace ? l.edgeKey(x + (a & 1), y + ((a >> 1) & 1), z + ((a >> 2) & 1), axis) : kInterior);
            }
            return local[slot];
          };
          // A loop without a fan apex gets a vertex of the cell's own at its center (no other
          // cell shares it).
          std::uint32_t centers[4] = {};
          for (std::size_t j = 0; j < cell.centers.size(); ++j) {
            Vec3 sum = Vec3::Zero();
            for (const std::uint8_t e : cell.centers[j]) sum += o.positions[edgeVertex(e)];
            centers[j] = std::uint32_t(o.positions.size());
            o.positions.push_back(sum / double(cell.centers[j].size()));
            o.keys.push_back(kInterior);
          }
          for (const auto& t : cell.triangles) {
            Tri tri{};
            for (int k = 0; k < 3; ++k) {
              const int e = t[std::size_t(k)];
              tri[std::size_t(k)] = e >= CaseTable::kCenter ? centers[e - CaseTable::kCenter] : edgeVertex(e);
            }
            o.triangles.push_back(tri);
          }
        }
    for (const std::size_t slot : used) local[slot] = kNone;
    return o.triangles.empty() ? nullptr : std::shared_ptr<const BlockMesh>(std::move(result));
  }

  // Every block, in parallel: reused from `reuse` where none of its bricks changed, skipped
  // where empty, extracted otherwise. Returns how many were extracted.
  static std::size_t extractBlocks(const ScalarGrid& grid, const Layout& l, const SurfaceCache* reuse, const std::vector<char>& changed,
                                   std::vector<std::shared_ptr<const BlockMesh>>& out) {
    std::atomic<std::size_t> extracted{0};
    parallelFor(l.blockCount, [&](std::size_t b) {
      const Index3 c0 = l.blockOrigin(b);
      if (reuse && !blockDirty(grid, changed, c0)) {
        out[b] = reuse->mBlocks[b];
        return;
      }
      if (blockEmpty(grid, l, c0)) return;
      ++extracted;
      out[b] = extractBlock(grid, l, c0);
    }, 4);
    return extracted;
  }

  // Remembers this extraction: the grid's bricks and every block's result.
  static void store(SurfaceCache& cache, const ScalarGrid& grid, const Layout& l, const std::vector<std::shared_ptr<const BlockMesh>>& out,
                    std::size_t extracted) {
    cache.mDims = l.dims;
    cache.mTransform = grid.transform();
    cache.mIso = l.iso;
    cache.mClose = l.closeAtBorder;
    cache.mBackground = grid.background();
    cache.mBricks.resize(grid.brickCount());
    cache.mUniform.resize(grid.brickCount());
    for (std::size_t b = 0; b < grid.brickCount(); ++b) {
      cache.mBricks[b] = grid.brickStorage(b);
      cache.mUniform[b] = grid.brickValue(b);
    }
    cache.mBlocks = out;
    cache.mExtracted = extracted;
  }

  // One mesh of the blocks: vertices on block faces are shared through their global edge keys.
  // Vertices are numbered in order of first appearance, block by block; only the shared ones
  // are looked up (serially, in that order), then the blocks are copied in parallel.
  static geometry::Mesh merge(const std::vector<std::shared_ptr<const BlockMesh>>& out) {
    std::vector<const BlockMesh*> blocks;
    for (const auto& o : out)
      if (o) blocks.push_back(o.get());
    std::vector<std::size_t> firstT(blocks.size() + 1, 0);
    std::size_t totalV = 0, shared = 0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      totalV += blocks[b]->positions.size();
      firstT[b + 1] = firstT[b] + blocks[b]->triangles.size();
      for (const std::uint64_t k : blocks[b]->keys) shared += k != kInterior;
    }
    // Each block's vertices' numbers in the mesh. A block numbers its new vertices from
    // firstNew[b] on (an edge has one vertex in a block), so a number below it was an earlier
    // block's.
    std::vector<std::size_t> firstV(blocks.size() + 1, 0);
    std::vector<std::uint32_t> remap(totalV), firstNew(blocks.size());
    EdgeKeyIndex global(shared);
    std::uint32_t next = 0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const BlockMesh& o = *blocks[b];
      firstV[b + 1] = firstV[b] + o.positions.size();
      firstNew[b] = next;
      for (std::size_t i = 0; i < o.positions.size(); ++i) {
        const std::uint32_t id = o.keys[i] == kInterior ? next : global.find(o.keys[i], next);
        remap[firstV[b] + i] = id;
        next += id == next;
      }
    }
    geometry::Mesh mesh;
    resizePrefaulted(mesh.positions, next);
    resizePrefaulted(mesh.triangles, firstT.back());
    parallelFor(blocks.size(), [&](std::size_t b) {
      const BlockMesh& o = *blocks[b];
      const std::uint32_t* map = &remap[firstV[b]];
      for (std::size_t i = 0; i < o.positions.size(); ++i)
        if (map[i] >= firstNew[b]) mesh.positions[map[i]] = o.positions[i];
      Tri* t = &mesh.triangles[firstT[b]];
      for (const Tri& s : o.triangles) *t++ = Tri{map[s[0]], map[s[1]], map[s[2]]};
    }, 16);
    return mesh;
  }
};

}  // namespace detail

geometry::Mesh extractSurface(const ScalarGrid& grid, const ExtractOptions& options, SurfaceCache* cache, const ProgressFn& progress) {
  using X = detail::Extraction;
  const X::Layout layout = X::layout(grid, options);
  if (layout.empty()) return {};
  const SurfaceCache* reuse = X::cacheMatches(cache, grid, layout) ? cache : nullptr;
  const std::vector<char> changed = X::changedBricks(grid, reuse);
  std::vector<std::shared_ptr<const detail::BlockMesh>> out(layout.blockCount);
  const std::size_t extracted = X::extractBlocks(grid, layout, reuse, changed, out);
  if (cache) X::store(*cache, grid, layout, out, extracted);
  reportProgress(progress, 0.8, "extract surface");
  geometry::Mesh mesh = X::merge(out);
  reportProgress(progress, 1.0, "extract surface");
  return mesh;
}

namespace {

// Taubin smoothing's working memory, kept by the calling thread from call to call (up to 4M
// vertices, about 110 MB): on the 2-core CI VM a fresh page costs more than the smoothing does
// on it (a 1.3M-triangle partition spent 80 of its 210 ms mapping the neighbour lists).
struct TaubinWorkspace {
  std::vector<std::uint32_t> start, fill, adj, offset, neighbours;
  std::vector<Vec3> next;
};

// Each vertex's neighbours, sorted and without repeats: those of v are
// neighbours[offset[v] .. offset[v + 1]). Each corner adds its triangle's two other vertices to
// its vertex's list in adj (start[v] .. start[v + 1]), sorted and made unique in place.
void vertexNeighbours(const geometry::Mesh& mesh, TaubinWorkspace& w) {
  const std::size_t nv = mesh.positions.size();
  resizePrefaulted(w.start, nv + 1);
  std::fill(w.start.begin(), w.start.end(), 0u);
  for (const Tri& t : mesh.triangles)
    for (auto v : t) w.start[v + 1] += 2;
  std::partial_sum(w.start.begin(), w.start.end(), w.start.begin());
  resizePrefaulted(w.fill, nv);
  std::copy(w.start.begin(), w.start.end() - 1, w.fill.begin());
  resizePrefaulted(w.adj, w.start.back());
  for (const Tri& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t at = w.fill[t[k]];
      w.fill[t[k]] = at + 2;
      w.adj[at] = t[(k + 1) % 3];
      w.adj[at + 1] = t[(k + 2) % 3];
    }
  resizePrefaulted(w.offset, nv + 1);
  w.offset[0] = 0;
  parallelFor(nv, [&](std::size_t v) {
    auto b = w.adj.begin() + w.start[v], e = w.adj.begin() + w.start[v + 1];
    std::sort(b, e);
    w.offset[v + 1] = std::uint32_t(std::unique(b, e) - b);  // a count until the sum below
  }, 4096);
  // Compacted (each edge was listed twice or more): the steps read half the memory.
  std::partial_sum(w.offset.begin(), w.offset.end(), w.offset.begin());
  resizePrefaulted(w.neighbours, w.offset[nv]);
  parallelFor(nv, [&](std::size_t v) {
    std::copy(w.adj.begin() + w.start[v], w.adj.begin() + w.start[v] + (w.offset[v + 1] - w.offset[v]), w.neighbours.begin() + w.offset[v]);
  }, 4096);
}

}  // namespace

void taubinSmooth(geometry::Mesh& mesh, int iterations, double lambda, double mu) {
  const std::size_t nv = mesh.positions.size();
  if (nv == 0 || iterations <= 0) return;
  thread_local TaubinWorkspace kept;
  TaubinWorkspace once;
  TaubinWorkspace& w = nv <= (std::size_t(1) << 22) ? kept : once;
  vertexNeighbours(mesh, w);
  std::vector<Vec3>& next = w.next;
  resizePrefaulted(next, nv);
  auto step = [&](double factor) {
    parallelFor(nv, [&](std::size_t v) {
      const std::uint32_t b = w.offset[v], e = w.offset[v + 1];
      if (b == e) {
        next[v] = mesh.positions[v];
        return;
      }
      Vec3 avg = Vec3::Zero();
      for (std::uint32_t k = b; k < e; ++k) avg += mesh.positions[w.neighbours[k]];
      avg /= double(e - b);
      next[v] = mesh.positions[v] + factor * (avg - mesh.positions[v]);
    }, 4096);
    mesh.positions.swap(next);
  };
  for (int i = 0; i < iterations; ++i) {
    step(lambda);
    step(mu);
  }
  // An even number of swaps: the mesh has its own buffer back and the workspace keeps its own.
}

}  // namespace cutaway::volume
