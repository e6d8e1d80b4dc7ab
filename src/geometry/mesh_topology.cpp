#include "cutaway/geometry/mesh_topology.h"

#include "cutaway/error.h"
#include "cutaway/geometry/vertex_buckets.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <string>
#include <unordered_map>

namespace cutaway::geometry {

namespace {

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

// One half-edge occurrence: undirected key, triangle, and whether it runs low -> high.
struct EdgeUse {
  std::uint64_t key;
  std::uint32_t tri;
  bool forward;
};

// The uses ordered by undirected edge, then triangle: a counting sort by the lower vertex
// (geometry/vertex_buckets.h), then each vertex's few uses ordered by the upper one. Linear;
// sorting all uses took most of a million-triangle check.
std::vector<EdgeUse> edgeUses(const Mesh& mesh) {
  std::vector<EdgeUse> uses;
  uses.reserve(mesh.triangles.size() * 3);
  const std::size_t vertices = mesh.positions.size();
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const Tri& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
      if (a == b) continue;
      std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
      if (hi >= vertices)
        throw Error(ErrorCode::InvalidArgument, "triangle " + std::to_string(t) + " uses vertex " + std::to_string(hi) + " of " + std::to_string(vertices));
      uses.push_back({(std::uint64_t(lo) << 32) | hi, t, a < b});
    }
  }
  VertexBuckets buckets;
  bucketByVertex(uses.size(), vertices, [&](std::size_t e) { return std::uint32_t(uses[e].key >> 32); }, buckets);
  std::vector<EdgeUse> sorted(uses.size());
  for (std::size_t k = 0; k < uses.size(); ++k) sorted[k] = uses[buckets.order[k]];  // stable: by triangle within a vertex
  for (std::size_t v = 0; v < vertices; ++v) {
    // By the upper vertex, stably, so each edge's uses stay in triangle order: an insertion
    // sort for the usual few, a merge sort for a fan of many.
    EdgeUse* b = sorted.data() + buckets.start[v];
    EdgeUse* e = sorted.data() + buckets.start[v + 1];
    if (e - b > 32) {
      std::stable_sort(b, e, [](const EdgeUse& x, const EdgeUse& y) { return x.key < y.key; });
      continue;
    }
    for (EdgeUse* x = b + 1; x < e; ++x)
      for (EdgeUse* y = x; y > b && (y - 1)->key > y->key; --y) std::swap(*(y - 1), *y);
  }
  return sorted;
}

// Calls f(first, n) for each undirected edge with its n uses first[0..n).
template <class F>
void forEachEdge(const std::vector<EdgeUse>& uses, F&& f) {
  const EdgeUse* p = uses.data();
  const EdgeUse* end = p + uses.size();
  while (p != end) {
    const EdgeUse* q = p;
    while (q != end && q->key == p->key) ++q;
    f(p, std::size_t(q - p));
    p = q;
  }
}

}  // namespace

std::vector<std::uint32_t> triangleComponents(const Mesh& mesh, std::size_t* count) {
  UnionFind uf(mesh.triangles.size());
  auto uses = edgeUses(mesh);
  forEachEdge(uses, [&](const EdgeUse* e, std::size_t n) {
    for (std::size_t k = 1; k < n; ++k) uf.unite(e[0].tri, e[k].tri);
  });
  std::vector<std::uint32_t> comp(mesh.triangles.size());
  std::unordered_map<std::uint32_t, std::uint32_t> ids;
  for (std::uint32_t t = 0; t < comp.size(); ++t) {
    auto [it, inserted] = ids.emplace(uf.find(t), std::uint32_t(ids.size()));
    comp[t] = it->second;
  }
  if (count) *count = ids.size();
  return comp;
}

MeshTopology analyzeTopology(const Mesh& mesh) {
  MeshTopology r;
  r.triangles = mesh.triangles.size();
  std::vector<char> used(mesh.positions.size(), 0);
  for (const auto& t : mesh.triangles) {
    for (auto v : t) used[v] = 1;
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) ++r.degenerateTriangles;
  }
  r.vertices = std::size_t(std::count(used.begin(), used.end(), 1));
  r.unusedVertices = mesh.positions.size() - r.vertices;

  auto uses = edgeUses(mesh);
  UnionFind triUf(mesh.triangles.size());
  forEachEdge(uses, [&](const EdgeUse* e, std::size_t n) {
    ++r.edges;
    if (n == 1) ++r.boundaryEdges;
    if (n > 2) ++r.nonManifoldEdges;
    if (n == 2 && e[0].forward == e[1].forward) ++r.misorientedEdges;
    for (std::size_t k = 1; k < n; ++k) triUf.unite(e[0].tri, e[k].tri);
  });
  std::vector<char> root(mesh.triangles.size(), 0);
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) root[triUf.find(t)] = 1;
  r.components = std::size_t(std::count(root.begin(), root.end(), 1));
  r.eulerCharacteristic = long(r.vertices) - long(r.edges) + long(r.triangles);

  // Vertex manifoldness: the triangles around a vertex must form one fan, i.e. be connected
  // through edges that contain the vertex.
  std::vector<std::uint32_t> start(mesh.positions.size() + 1, 0);
  for (const auto& t : mesh.triangles)
    for (auto v : t) ++start[v + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> incident(start.back());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t)
    for (auto v : mesh.triangles[t]) incident[fill[v]++] = t;
  std::vector<std::uint32_t> local;
  for (std::uint32_t v = 0; v < mesh.positions.size(); ++v) {
    const std::uint32_t b = start[v], e = start[v + 1];
    if (e - b < 2) continue;
    // Small union-find over this vertex's triangles, joined when they share another vertex.
    local.resize(e - b);
    std::iota(local.begin(), local.end(), 0u);
    auto find = [&](std::uint32_t x) {
      while (local[x] != x) x = local[x] = local[local[x]];
      return x;
    };
    for (std::uint32_t i = b; i < e; ++i)
      for (std::uint32_t j = i + 1; j < e; ++j) {
        const Tri& ti = mesh.triangles[incident[i]];
        const Tri& tj = mesh.triangles[incident[j]];
        bool share = false;
        for (auto a : ti)
          if (a != v)
            for (auto c : tj)
              if (c == a) share = true;
        if (share) local[find(i - b)] = find(j - b);
      }
    std::size_t fans = 0;
    for (std::uint32_t i = 0; i < e - b; ++i) fans += find(i) == i;
    if (fans > 1) ++r.nonManifoldVertices;
  }
  return r;
}

void requireClosedManifold(const Mesh& m, const std::string& what) {
  try {
    m.validate();
  } catch (const Error& e) {
    throw Error(ErrorCode::InvalidArgument, what + ": " + e.what());
  }
  if (m.empty()) throw Error(ErrorCode::InvalidArgument, what + " has no triangles");
  const auto t = analyzeTopology(m);
  if (!t.watertight())
    throw Error(ErrorCode::InvalidArgument, what + " is not closed (" + std::to_string(t.boundaryEdges) + " boundary edges, " +
                                                std::to_string(t.nonManifoldEdges) + " non-manifold edges)");
  if (!t.manifold())
    throw Error(ErrorCode::InvalidArgument, what + " is not manifold (" + std::to_string(t.nonManifoldVertices) +
                                                " non-manifold vertices, " + std::to_string(t.degenerateTriangles) + " degenerate triangles)");
  if (!t.oriented())
    throw Error(ErrorCode::InvalidArgument, what + " is not consistently oriented (" + std::to_string(t.misorientedEdges) + " edges)");
}

double signedVolume(const Mesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.positions[t[0]];
    const Vec3& b = mesh.positions[t[1]];
    const Vec3& c = mesh.positions[t[2]];
    v += a.dot(b.cross(c));
  }
  return v / 6.0;
}

std::vector<double> componentVolumes(const Mesh& mesh) {
  std::size_t count = 0;
  const std::vector<std::uint32_t> component = triangleComponents(mesh, &count);
  std::vector<double> volumes(count, 0.0);
  // Each component's tetrahedra from one of its own vertices, not the origin: far from the
  // origin the sum of large terms would lose a small shell's volume.
  std::vector<Vec3> origin(count);
  std::vector<bool> seen(count, false);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const std::uint32_t c = component[t];
    if (!seen[c]) {
      seen[c] = true;
      origin[c] = mesh.positions[tri[0]];
    }
    const Vec3 a = mesh.positions[tri[0]] - origin[c], b = mesh.positions[tri[1]] - origin[c], d = mesh.positions[tri[2]] - origin[c];
    volumes[c] += a.dot(b.cross(d)) / 6.0;
  }
  return volumes;
}

double surfaceArea(const Mesh& mesh) {
  double a = 0;
  for (const auto& t : mesh.triangles)
    a += 0.5 * (mesh.positions[t[1]] - mesh.positions[t[0]])
                   .cross(mesh.positions[t[2]] - mesh.positions[t[0]])
                   .norm();
  return a;
}

double windingNumber(const Mesh& mesh, const Vec3& p) {
  double total = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.positions[t[0]] - p, b = mesh.positions[t[1]] - p, c = mesh.positions[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    // Van Oosterom and Strackee's solid angle of a triangle seen from the origin.
    total += 2.0 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb);
  }
  return total / (4.0 * M_PI);
}

Mesh weldVertices(const Mesh& mesh) {
  struct Key {
    double x, y, z;
    bool operator==(const Key& o) const {
      return std::memcmp(this, &o, sizeof(Key)) == 0;
    }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 1469598103934665603ull;
      const unsigned char* p = reinterpret_cast<const unsigned char*>(&k);
      for (std::size_t i = 0; i < sizeof(Key); ++i) h = (h ^ p[i]) * 1099511628211ull;
      return std::size_t(h);
    }
  };
  Mesh out;
  out.groupNames = mesh.groupNames;
  std::unordered_map<Key, std::uint32_t, Hash> map;
  std::vector<std::uint32_t> remap(mesh.positions.size());
  for (std::uint32_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3& p = mesh.positions[i];
    // +0.0 makes -0.0 and 0.0 the same key.
    Key k{p.x() + 0.0, p.y() + 0.0, p.z() + 0.0};
    auto [it, inserted] = map.emplace(k, std::uint32_t(out.positions.size()));
    if (inserted) {
      out.positions.push_back(p);
      if (!mesh.normals.empty()) out.normals.push_back(mesh.normals[i]);
      if (!mesh.colors.empty()) out.colors.push_back(mesh.colors[i]);
      if (!mesh.uvs.empty()) out.uvs.push_back(mesh.uvs[i]);
    }
    remap[i] = it->second;
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    Tri tri{remap[mesh.triangles[t][0]], remap[mesh.triangles[t][1]], remap[mesh.triangles[t][2]]};
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) continue;
    out.triangles.push_back(tri);
    if (!mesh.groups.empty()) out.groups.push_back(mesh.groups[t]);
  }
  return out;
}

}  // namespace cutaway::geometry
