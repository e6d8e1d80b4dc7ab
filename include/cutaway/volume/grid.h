#pragma once
/// Dense bricked voxel grids. The grid is split into 8^3 bricks; a brick whose voxels all hold
/// one value is stored as that value alone, so empty space and solid interiors cost nothing.
/// Allocated bricks are shared between copies and copied on first write, so copying a grid
/// (an undo snapshot) costs one pointer per brick.
///
/// Our own code rather than OpenVDB: full-interior labels and distance fields run much faster
/// dense (measured: OpenVDB full-interior mesh-to-volume 24.8 s vs about 2 s for a dense exact
/// EDT at 512^3).

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh.h"
#include "cutaway/hash.h"

namespace cutaway::volume {

using Index3 = Eigen::Vector3i;

/// Maps voxel coordinates to world coordinates: voxel (i, j, k) has its center at
/// origin + voxelSize * (i, j, k).
struct GridTransform {
  Vec3 origin = Vec3::Zero();
  double voxelSize = 1.0;  ///< world length of a voxel edge, > 0

  Vec3 toWorld(const Vec3& voxel) const { return origin + voxelSize * voxel; }
  Vec3 toVoxel(const Vec3& world) const { return (world - origin) / voxelSize; }
  bool operator==(const GridTransform&) const = default;
};

/// Largest supported resolution along any axis.
inline constexpr int kMaxGridResolution = 512;

template <class T>
class Grid {
 public:
  static constexpr int kBrickLog2 = 3;
  static constexpr int kBrickSize = 1 << kBrickLog2;
  static constexpr int kBrickVoxels = kBrickSize * kBrickSize * kBrickSize;
  using Brick = std::array<T, kBrickVoxels>;

  Grid() = default;
  /// A grid of `dims` voxels (each in [1, kMaxGridResolution]) filled with `background`.
  Grid(const Index3& dims, T background, const GridTransform& transform = {})
      : mDims(dims), mBackground(background), mTransform(transform) {
    for (int a = 0; a < 3; ++a)
      if (dims[a] < 1 || dims[a] > kMaxGridResolution)
        throw Error(ErrorCode::InvalidArgument, "grid resolution along axis " + std::to_string(a) + " must be in [1, " +
                                                    std::to_string(kMaxGridResolution) + "], got " + std::to_string(dims[a]));
    if (!(transform.voxelSize > 0) || !transform.origin.allFinite())
      throw Error(ErrorCode::InvalidArgument, "grid voxel size must be > 0 and origin finite, got voxel size " +
                                                  std::to_string(transform.voxelSize));
    mBrickDims = (dims.array() + (kBrickSize - 1)) / kBrickSize;
    mSlots.assign(std::size_t(mBrickDims.prod()), Slot{nullptr, background});
  }

  const Index3& dims() const { return mDims; }
  const Index3& brickDims() const { return mBrickDims; }
  std::size_t brickCount() const { return mSlots.size(); }
  T background() const { return mBackground; }
  const GridTransform& transform() const { return mTransform; }
  void setTransform(const GridTransform& t) { mTransform = t; }

  bool inside(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < mDims.x() && j < mDims.y() && k < mDims.z();
  }
  std::size_t brickIndex(int bi, int bj, int bk) const {
    return std::size_t(bi) + std::size_t(mBrickDims.x()) * (std::size_t(bj) + std::size_t(mBrickDims.y()) * std::size_t(bk));
  }
  Index3 brickCoord(std::size_t b) const {
    const int bx = mBrickDims.x(), by = mBrickDims.y();
    return Index3(int(b % bx), int((b / bx) % by), int(b / (std::size_t(bx) * by)));
  }
  static int voxelOffset(int i, int j, int k) {
    constexpr int m = kBrickSize - 1;
    return (i & m) | ((j & m) << kBrickLog2) | ((k & m) << (2 * kBrickLog2));
  }

  /// Value at voxel (i, j, k); the background outside the grid.
  T get(int i, int j, int k) const {
    if (!inside(i, j, k)) return mBackground;
    const Slot& s = mSlots[brickIndex(i >> kBrickLog2, j >> kBrickLog2, k >> kBrickLog2)];
    return s.data ? (*s.data)[voxelOffset(i, j, k)] : s.uniform;
  }
  /// The values of `count` voxels from (i, j, k) along +x, into out[0 .. count): get() of each,
  /// a brick at a time.
  void getRow(int i, int j, int k, int count, T* out) const {
    if (j < 0 || k < 0 || j >= mDims.y() || k >= mDims.z()) {
      std::fill(out, out + count, mBackground);
      return;
    }
    const int end = i + count;
    for (int x = i; x < end;) {
      if (x < 0 || x >= mDims.x()) {
        const int stop = x < 0 ? std::min(0, end) : end;
        std::fill(out + (x - i), out + (stop - i), mBackground);
        x = stop;
        continue;
      }
      const int stop = std::min({end, mDims.x(), ((x >> kBrickLog2) + 1) << kBrickLog2});
      const Slot& s = mSlots[brickIndex(x >> kBrickLog2, j >> kBrickLog2, k >> kBrickLog2)];
      if (s.data) std::copy_n(s.data->begin() + voxelOffset(x, j, k), stop - x, out + (x - i));
      else std::fill(out + (x - i), out + (stop - i), s.uniform);
      x = stop;
    }
  }
  /// Sets voxel (i, j, k); throws Error(InvalidArgument) outside the grid.
  void set(int i, int j, int k, T v) {
    if (!inside(i, j, k))
      throw Error(ErrorCode::InvalidArgument, "voxel (" + std::to_string(i) + ", " + std::to_string(j) + ", " +
                                                  std::to_string(k) + ") is outside the grid");
    std::size_t b = brickIndex(i >> kBrickLog2, j >> kBrickLog2, k >> kBrickLog2);
    Slot& s = mSlots[b];
    if (!s.data && s.uniform == v) return;
    writableBrick(b)[voxelOffset(i, j, k)] = v;
  }

  /// Whether brick b holds one value for all its voxels without storage.
  bool brickUniform(std::size_t b) const { return !mSlots[b].data; }
  /// The uniform value of brick b (meaningful when brickUniform(b)).
  T brickValue(std::size_t b) const { return mSlots[b].uniform; }
  /// Read-only voxels of brick b, or nullptr when it is uniform.
  const Brick* brickData(std::size_t b) const { return mSlots[b].data.get(); }
  /// Writable voxels of brick b, allocating it (or copying it, if shared) first.
  Brick& writableBrick(std::size_t b) {
    Slot& s = mSlots[b];
    if (!s.data) {
      auto brick = std::make_shared<Brick>();
      brick->fill(s.uniform);
      s.data = std::move(brick);
    } else if (s.data.use_count() > 1) {
      s.data = std::make_shared<Brick>(*s.data);
    }
    return *s.data;
  }
  /// Makes brick b uniform with value v, releasing its storage.
  void setBrickUniform(std::size_t b, T v) { mSlots[b] = Slot{nullptr, v}; }
  /// Shared ownership of brick b's storage (nullptr when uniform); holding it keeps the
  /// storage, and so its address, alive, which lets callers detect unchanged bricks.
  std::shared_ptr<const Brick> brickStorage(std::size_t b) const { return mSlots[b].data; }
  /// Whether brick b's storage is shared with another grid (copy-on-write pending).
  bool brickShared(std::size_t b) const { return mSlots[b].data && mSlots[b].data.use_count() > 1; }

  /// Sets every voxel to v and releases all brick storage.
  void fill(T v) {
    for (auto& s : mSlots) s = Slot{nullptr, v};
  }
  /// Releases the storage of bricks whose voxels are all equal; returns how many it released.
  std::size_t compact() {
    std::size_t released = 0;
    for (auto& s : mSlots) {
      if (!s.data) continue;
      const Brick& d = *s.data;
      bool same = true;
      for (int n = 1; n < kBrickVoxels && same; ++n) same = d[n] == d[0];
      if (same) {
        s = Slot{nullptr, d[0]};
        ++released;
      }
    }
    return released;
  }
  /// Number of bricks with their own storage.
  std::size_t allocatedBricks() const {
    std::size_t n = 0;
    for (const auto& s : mSlots) n += s.data != nullptr;
    return n;
  }
  /// Bytes of voxel storage (allocated bricks only, shared ones counted each time).
  std::size_t voxelBytes() const { return allocatedBricks() * sizeof(Brick); }

  /// Trilinear interpolation at a world position (background outside).
  double sample(const Vec3& world) const {
    Vec3 v = mTransform.toVoxel(world);
    Eigen::Vector3d f = v.array().floor();
    return interpolate(f.cast<int>(), v - f);
  }
  /// Trilinear interpolation in the cell whose lowest corner is voxel i0, at fractions t in
  /// [0, 1) (background outside); what sample() computes, for callers that know the cell.
  double interpolate(const Index3& i0, const Vec3& t) const {
    double r = 0;
    constexpr int m = kBrickSize - 1;
    if (((i0.x() & m) < m) && ((i0.y() & m) < m) && ((i0.z() & m) < m) && inside(i0.x(), i0.y(), i0.z()) &&
        inside(i0.x() + 1, i0.y() + 1, i0.z() + 1)) {
      // The eight corners lie in one brick (7 of 8 cells): one slot lookup, the same sums.
      const Slot& s = mSlots[brickIndex(i0.x() >> kBrickLog2, i0.y() >> kBrickLog2, i0.z() >> kBrickLog2)];
      const int base = voxelOffset(i0.x(), i0.y(), i0.z());
      for (int c = 0; c < 8; ++c) {
        int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
        double w = (dx ? t.x() : 1 - t.x()) * (dy ? t.y() : 1 - t.y()) * (dz ? t.z() : 1 - t.z());
        if (w != 0) r += w * double(s.data ? (*s.data)[base + dx + (dy << kBrickLog2) + (dz << (2 * kBrickLog2))] : s.uniform);
      }
      return r;
    }
    for (int c = 0; c < 8; ++c) {
      int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
      double w = (dx ? t.x() : 1 - t.x()) * (dy ? t.y() : 1 - t.y()) * (dz ? t.z() : 1 - t.z());
      if (w != 0) r += w * double(get(i0.x() + dx, i0.y() + dy, i0.z() + dz));
    }
    return r;
  }

  /// World-space box covering the voxel centers.
  geometry::Box3 bounds() const {
    geometry::Box3 b;
    b.extend(mTransform.toWorld(Vec3::Zero()));
    b.extend(mTransform.toWorld((mDims - Index3::Ones()).cast<double>()));
    return b;
  }

  /// Digest of the logical content (dims, transform, background, every voxel value): equal for
  /// grids that hold the same values, however their bricks are stored.
  void digest(Digest& d) const {
    d.value(mDims.x()); d.value(mDims.y()); d.value(mDims.z());
    d.value(mTransform.origin.x()); d.value(mTransform.origin.y()); d.value(mTransform.origin.z());
    d.value(mTransform.voxelSize);
    d.value(mBackground);
    for (const auto& s : mSlots) {
      // A brick is hashed as the digest of its 512 values, so uniform and allocated bricks
      // with the same values agree.
      Digest bd;
      if (s.data) bd.bytes(s.data->data(), sizeof(Brick));
      else
        for (int n = 0; n < kBrickVoxels; ++n) bd.value(s.uniform);
      d.value(bd.result());
    }
  }

  /// Logical equality (same dims, transform, background and voxel values).
  bool operator==(const Grid& o) const {
    if (mDims != o.mDims || !(mTransform == o.mTransform) || !(mBackground == o.mBackground)) return false;
    for (std::size_t b = 0; b < mSlots.size(); ++b) {
      const Slot &x = mSlots[b], &y = o.mSlots[b];
      if (x.data == y.data && x.uniform == y.uniform) continue;
      for (int n = 0; n < kBrickVoxels; ++n) {
        T a = x.data ? (*x.data)[n] : x.uniform, c = y.data ? (*y.data)[n] : y.uniform;
        if (!(a == c)) return false;
      }
    }
    return true;
  }

 private:
  struct Slot {
    std::shared_ptr<Brick> data;  ///< nullptr: every voxel equals `uniform`
    T uniform{};
  };
  Index3 mDims = Index3::Zero();
  Index3 mBrickDims = Index3::Zero();
  T mBackground{};
  GridTransform mTransform;
  std::vector<Slot> mSlots;
};

/// Signed distance or coverage values (negative inside for signed distances).
using ScalarGrid = Grid<float>;
/// Region labels, 0 = empty.
using LabelGrid = Grid<std::uint8_t>;

}  // namespace cutaway::volume
