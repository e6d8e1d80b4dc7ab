#include "cutaway/geometry/mesh.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <string>

#include "cutaway/error.h"

namespace cutaway::geometry {

void Mesh::validate() const {
  auto fail = [](const std::string& m) { throw Error(ErrorCode::InvalidArgument, "mesh: " + m); };
  const std::size_t nv = positions.size();
  for (std::size_t i = 0; i < nv; ++i)
    if (!positions[i].allFinite()) fail("vertex " + std::to_string(i) + " has a non-finite coordinate");
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (auto v : triangles[t])
      if (v >= nv)
        fail("triangle " + std::to_string(t) + " uses vertex " + std::to_string(v) + " of " +
             std::to_string(nv));
  auto check = [&](std::size_t n, std::size_t want, const char* what) {
    if (n != 0 && n != want)
      fail(std::string(what) + " has " + std::to_string(n) + " entries, expected " + std::to_string(want));
  };
  check(normals.size(), nv, "normals");
  check(colors.size(), nv, "colors");
  check(uvs.size(), nv, "uvs");
  check(groups.size(), triangles.size(), "groups");
  for (std::size_t t = 0; t < groups.size(); ++t)
    if (!groupNames.empty() && groups[t] >= groupNames.size())
      fail("triangle " + std::to_string(t) + " has group " + std::to_string(groups[t]) +
           " but only " + std::to_string(groupNames.size()) + " group names");
}

Box3 Mesh::bounds() const {
  Box3 b;
  for (const auto& p : positions) b.extend(p);
  return b;
}

void Mesh::computeNormals() {
  std::vector<Vec3> acc(positions.size(), Vec3::Zero());
  for (const auto& t : triangles) {
    // Unnormalized cross product = twice the area times the unit normal: area weighting.
    Vec3 n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    for (auto v : t) acc[v] += n;
  }
  normals.resize(positions.size());
  for (std::size_t i = 0; i < acc.size(); ++i) {
    double len = acc[i].norm();
    normals[i] = len > 0 ? Vec3f((acc[i] / len).cast<float>()) : Vec3f(0, 0, 1);
  }
}

void Mesh::append(const Mesh& o) {
  const auto base = static_cast<std::uint32_t>(positions.size());
  const std::size_t nv = positions.size(), nt = triangles.size();
  auto merge = [](auto& mine, const auto& theirs, std::size_t myCount, std::size_t theirCount,
                  const auto& fill) {
    if (mine.empty() && theirs.empty()) return;
    if (mine.empty()) mine.assign(myCount, fill);
    if (theirs.empty()) mine.insert(mine.end(), theirCount, fill);
    else mine.insert(mine.end(), theirs.begin(), theirs.end());
  };
  merge(normals, o.normals, nv, o.positions.size(), Vec3f(0, 0, 1));
  merge(colors, o.colors, nv, o.positions.size(), Color{});
  merge(uvs, o.uvs, nv, o.positions.size(), Eigen::Vector2f(0, 0));
  // Groups: the other mesh's group names are appended after ours.
  const auto groupBase = static_cast<std::uint32_t>(groupNames.size());
  if (!groups.empty() || !o.groups.empty()) {
    if (groups.empty()) groups.assign(nt, 0);
    if (o.groups.empty()) groups.insert(groups.end(), o.triangles.size(), groupBase);
    else
      for (auto g : o.groups) groups.push_back(g + groupBase);
  }
  groupNames.insert(groupNames.end(), o.groupNames.begin(), o.groupNames.end());
  positions.insert(positions.end(), o.positions.begin(), o.positions.end());
  for (const auto& t : o.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

void Mesh::transform(const Mat3& m, const Vec3& t) {
  for (auto& p : positions) p = m * p + t;
  if (!normals.empty()) {
    Mat3 nm = m.inverse().transpose();
    for (auto& n : normals) n = (nm * n.cast<double>()).normalized().cast<float>();
  }
  // A mirroring transform turns the surface inside out; flip the winding to keep it outward.
  if (m.determinant() < 0)
    for (auto& tri : triangles) std::swap(tri[1], tri[2]);
}

Mesh Mesh::extractGroup(std::uint32_t group) const {
  Mesh out;
  std::vector<std::uint32_t> remap(positions.size(), UINT32_MAX);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (groups.empty() ? group != 0 : groups[t] != group) continue;
    Tri tri{};
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = triangles[t][std::size_t(k)];
      if (remap[v] == UINT32_MAX) {
        remap[v] = std::uint32_t(out.positions.size());
        out.positions.push_back(positions[v]);
        if (!normals.empty()) out.normals.push_back(normals[v]);
        if (!colors.empty()) out.colors.push_back(colors[v]);
        if (!uvs.empty()) out.uvs.push_back(uvs[v]);
      }
      tri[std::size_t(k)] = remap[v];
    }
    out.triangles.push_back(tri);
  }
  return out;
}

void Mesh::setColor(const Color& c) { colors.assign(positions.size(), c); }

void Mesh::clearAttributes(KeepGroups keep) {
  normals.clear();
  colors.clear();
  uvs.clear();
  groupNames.clear();
  if (keep == KeepGroups::No) groups.clear();
}

void Mesh::digest(Digest& d) const {
  d.array(positions);
  d.array(triangles);
  d.array(normals);
  d.array(colors);
  d.array(uvs);
  d.array(groups);
  d.value(groupNames.size());
  for (const auto& g : groupNames) d.string(g);
}

}  // namespace cutaway::geometry
