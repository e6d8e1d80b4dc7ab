// As-rigid-as-possible shape manipulation (Igarashi, Moscovich and Hughes 2005; see arap_2d.h).
//
// Step 1 in complex form: a vertex z = x + iy and R90 = multiplication by i, so the residual of
// triangle edge (a, b) with opposite vertex c is e = z_c - z_a - w (z_b - z_a), w = (p_c - p_a) /
// (p_b - p_a) from the rest positions p, and E1 = z^H H z with H Hermitian, n x n. That is the
// paper's real 2n x 2n system (H commutes with the rotation of all vertices, E1 being
// similarity-invariant), at about half the factorization work. Step 2 is the paper's: the graph
// Laplacian of the triangles' edges, solved for x + iy at once. The fit of step 2 (the
// paper's 4 x 4 least squares over the similarity images of the rest triangle) is the
// Procrustes solution a = sum conj(p_k - p_c) (z_k - z_c), normalized to a rotation a / |a|.
//
// Handles are eliminated by zeroing their rows and columns (1 on the diagonal) inside the one
// sparsity pattern of the mesh: Eigen orders that pattern once per mesh (analyzePattern) and a
// handle set costs a numeric factorization only. The factors are copied into flat arrays so
// that a drag runs our own allocation-free triangular solves.
//
// A later change of the handle set does not re-factor: against the factored base set B, the
// handles added since (free in B) are constraints with Lagrange multipliers and the handles
// removed since (fixed in B) are unknowns bordering the system. Block elimination leaves one
// solve with the base factor plus a dense k x k Schur complement, k = the number of changed
// handles: a change costs one solve per changed handle (cached by vertex), a drag k more
// multiply-adds per vertex. Past kMaxUpdate changes, or when the Schur complement is nearly
// singular, the new set is factored afresh and becomes the base.

#include "cutaway/deform/arap_2d.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <sstream>
#include <string>
#include <type_traits>

#include "cutaway/error.h"

namespace cutaway::deform {

namespace {

using Complex = std::complex<double>;
using CMat = Eigen::SparseMatrix<Complex, Eigen::ColMajor, int>;
using RMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// The map from handle positions to vertex positions pays when it is cheaper per drag than the
// two triangular solves, and its precomputation (one solve per handle) stays small.
constexpr int kMaxMapHandles = 12;
// Handle changes handled against the base factor before a fresh factorization.
constexpr int kMaxUpdate = 24;
// A pivot below this share of the largest one means a (numerically) singular system.
constexpr double kSingularPivot = 1e-11;

// Complex products spelled out: std::complex's operator* checks for NaN (a libcall) unless
// compiled with -ffast-math, which this library never is.
inline Complex mul(const Complex& a, const Complex& b) {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}
inline Complex mul(double a, const Complex& b) { return {a * b.real(), a * b.imag()}; }
inline Complex mulConj(const Complex& a, const Complex& b) {  // conj(a) * b
  return {a.real() * b.real() + a.imag() * b.imag(), a.real() * b.imag() - a.imag() * b.real()};
}
inline Complex mulConj(double a, const Complex& b) { return {a * b.real(), a * b.imag()}; }
inline Complex toComplex(const Vec2& p) { return {p.x(), p.y()}; }

std::string str(const Vec2& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

[[noreturn]] void fail(const std::string& message) { throw Error(ErrorCode::InvalidArgument, message); }

bool finite(const Vec2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

// L D L^H of P A P^T in flat arrays: L unit lower triangular by columns (strict part only).
template <class Scalar>
struct Factor {
  int n = 0;
  std::vector<int> colStart, row;
  std::vector<Scalar> value;
  std::vector<double> invD;
  std::vector<int> perm;  // original index i -> factored index perm[i]

  template <class Solver>
  void copyFrom(const Solver& solver) {
    const auto& L = solver.matrixL().nestedExpression();
    n = int(L.cols());
    colStart.assign(L.outerIndexPtr(), L.outerIndexPtr() + n + 1);
    const int nnz = colStart[n];
    row.assign(L.innerIndexPtr(), L.innerIndexPtr() + nnz);
    value.assign(L.valuePtr(), L.valuePtr() + nnz);
    invD.resize(n);
    for (int i = 0; i < n; ++i) invD[i] = 1.0 / std::real(solver.vectorD()[i]);
    const auto& p = solver.permutationP().indices();
    perm.assign(p.data(), p.data() + n);
  }

  // Solves A x = b in place; `work` has n entries.
  void solve(Complex* x, Complex* work) const {
    for (int i = 0; i < n; ++i) work[perm[i]] = x[i];
    for (int j = 0; j < n; ++j) {
      const Complex yj = work[j];
      for (int p = colStart[j]; p < colStart[j + 1]; ++p) work[row[p]] -= mul(value[p], yj);
    }
    for (int j = 0; j < n; ++j) work[j] *= invD[j];
    for (int j = n - 1; j >= 0; --j) {
      Complex s = work[j];
      for (int p = colStart[j]; p < colStart[j + 1]; ++p) s -= mulConj(value[p], work[row[p]]);
      work[j] = s;
    }
    for (int i = 0; i < n; ++i) x[i] = work[perm[i]];
  }
};

// At most two distinct points seen: a part of the mesh is pinned by two.
struct Pins {
  int count = 0;
  Vec2 first;
  void add(const Vec2& p) {
    if (count == 0) {
      first = p;
      count = 1;
    } else if (count == 1 && p != first) {
      count = 2;
    }
  }
};

// What depends on the mesh only.
struct MeshState {
  Mesh2 mesh;
  int n = 0;
  // The lower triangle (diagonal included) of the vertex adjacency, by columns; both matrices
  // share it. The base values are the matrices without handles.
  std::vector<int> colStart, row;
  std::vector<Complex> base1;  // step 1: H
  std::vector<double> base2;   // step 2: the Laplacian
  // Per triangle: conj(p_k - centroid) (the fit) and 3 (p_k - centroid) (step 2's right side).
  std::vector<std::array<Complex, 3>> fitWeight, rhsWeight;
  // Parts joined by edges: each triangle's part, and the vertices shared between parts.
  int partCount = 0;
  std::vector<int> triPart;
  std::vector<int> vertexPartStart, vertexParts;  // each vertex's parts, by vertex
  std::vector<int> partTriangleCount, partFirstTriangle;
};

template <class MS>
using SparseOf = Eigen::SparseMatrix<MS, Eigen::ColMajor, int>;

// A small dense LU with partial pivoting, allocation-free once sized.
struct DenseLu {
  int k = 0;
  std::vector<Complex> lu;
  std::vector<int> pivot;
  // Factors; false when a pivot is below 1e-10 of its column's largest entry (near-singular).
  bool factor(std::vector<Complex> a, int size) {
    k = size;
    lu = std::move(a);
    pivot.resize(k);
    for (int c = 0; c < k; ++c) {
      double scale = 0;
      for (int r = 0; r < k; ++r) scale = std::max(scale, std::abs(lu[std::size_t(r) * k + c]));
      int best = c;
      for (int r = c + 1; r < k; ++r)
        if (std::abs(lu[std::size_t(r) * k + c]) > std::abs(lu[std::size_t(best) * k + c])) best = r;
      pivot[c] = best;
      if (best != c)
        for (int j = 0; j < k; ++j) std::swap(lu[std::size_t(c) * k + j], lu[std::size_t(best) * k + j]);
      const Complex d = lu[std::size_t(c) * k + c];
      if (!(std::abs(d) > 1e-10 * scale)) return false;
      for (int r = c + 1; r < k; ++r) {
        const Complex f = lu[std::size_t(r) * k + c] / d;
        lu[std::size_t(r) * k + c] = f;
        for (int j = c + 1; j < k; ++j) lu[std::size_t(r) * k + j] -= mul(f, lu[std::size_t(c) * k + j]);
      }
    }
    return true;
  }
  void solve(Complex* x) const {
    for (int c = 0; c < k; ++c) std::swap(x[c], x[pivot[c]]);  // P, then L (rows were swapped whole)
    for (int c = 0; c < k; ++c)
      for (int r = c + 1; r < k; ++r) x[r] -= mul(lu[std::size_t(r) * k + c], x[c]);
    for (int r = k - 1; r >= 0; --r) {
      Complex v = x[r];
      for (int j = r + 1; j < k; ++j) v -= mul(lu[std::size_t(r) * k + j], x[j]);
      x[r] = v / lu[std::size_t(r) * k + r];
    }
  }
};

// One step's constrained minimization: z^H K z - 2 Re(b^H z) with z fixed at the handles,
// K Hermitian on the mesh pattern (step 1: H, complex; step 2: the Laplacian, real).
template <class MS>
class StepSolver {
 public:
  void reset(const MeshState* s, const std::vector<MS>* base, const char* name) {
    mS = s;
    mBase = base;
    mName = name;
    mHasBase = false;
    mAnalyzed = false;
    mColumns.clear();
    mMat = SparseOf<MS>();
  }
  void clear() { mPrepared = false; }
  bool prepared() const { return mPrepared; }

  // Prepares for the handle set `ids` (handleOf: vertex -> index in ids, or -1). Throws
  // Error(InvalidArgument) when the system is numerically singular; it is then unprepared.
  void prepare(const std::vector<int>& ids, const std::vector<int>& handleOf) {
    mPrepared = false;
    const int n = mS->n;
    int changed = 0;
    if (mHasBase)
      for (int v = 0; v < n; ++v) changed += (handleOf[v] >= 0) != bool(mInBase[v]);
    if (!mHasBase || changed > kMaxUpdate || !update(ids, handleOf)) {
      factorBase(handleOf);
      if (!update(ids, handleOf)) throw Error(ErrorCode::Internal, std::string("ARAP ") + mName + ": no update on a fresh base");
    }
    mPrepared = true;
  }

  // Writes the minimizer into z (n entries) for the right side b (n entries, or null for 0)
  // and the handle positions q (one per handle, in the order of prepare()). Allocation-free.
  void solve(const Complex* b, const Complex* q, Complex* z) {
    const int n = mS->n;
    for (int i = 0; i < n; ++i) z[i] = b && !mInBase[i] ? b[i] : Complex(0);
    for (const auto& c : mCouple) z[c.row] += mul(c.c, q[c.handle]);
    const int nr = int(mRemoved.size()), k = nr + int(mAdded.size());
    for (int r = 0; r < nr; ++r) mT[r] = b ? b[mRemoved[r]] : Complex(0);
    for (const auto& c : mCoupleR) mT[c.row] += mul(c.c, q[c.handle]);
    mFactor.solve(z, mWork.data());
    if (k > 0) {
      for (const auto& e : mBorder) mT[e.r] -= mul(e.c, z[e.i]);
      for (int a = 0; a < int(mAdded.size()); ++a) mT[nr + a] = q[mAddedHandle[a]] - z[mAdded[a]];
      mLu.solve(mT.data());
      for (int i = 0; i < n; ++i) {
        if (mInBase[i]) continue;
        const Complex* y = mY.data() + std::size_t(i) * k;
        Complex acc(0);
        for (int j = 0; j < k; ++j) acc += mul(y[j], mT[j]);
        z[i] -= acc;
      }
      for (int r = 0; r < nr; ++r) z[mRemoved[r]] = mT[r];
    }
    for (std::size_t h = 0; h < mHandles.size(); ++h) z[mHandles[h]] = q[h];
  }

  // The response to handle j at 1 and the other handles at 0 (no right side): a column of
  // the map from handle positions to vertex positions. Against the base it costs no
  // triangular solve but the first for each base vertex (cached).
  void solveUnit(int j, Complex* z) {
    const int n = mS->n, v = mHandles[j];
    const int nr = int(mRemoved.size()), k = nr + int(mAdded.size());
    std::fill(z, z + n, Complex(0));
    if (mInBase[v]) {
      const std::vector<Complex>& col = column(v, 0);  // A^-1 H(free, v)
      for (int i = 0; i < n; ++i)
        if (!mInBase[i]) z[i] = -col[i];
    }
    if (k > 0) {
      std::fill(mT.begin(), mT.end(), Complex(0));
      for (const auto& c : mCoupleR)
        if (c.handle == j) mT[c.row] += toC(c.c);
      for (const auto& e : mBorder) mT[e.r] -= mul(e.c, z[e.i]);
      for (int a = 0; a < int(mAdded.size()); ++a) mT[nr + a] = (mAdded[a] == v ? Complex(1) : Complex(0)) - z[mAdded[a]];
      mLu.solve(mT.data());
      for (int i = 0; i < n; ++i) {
        if (mInBase[i]) continue;
        const Complex* y = mY.data() + std::size_t(i) * k;
        Complex acc(0);
        for (int c = 0; c < k; ++c) acc += mul(y[c], mT[c]);
        z[i] -= acc;
      }
      for (int r = 0; r < nr; ++r) z[mRemoved[r]] = mT[r];
    }
    for (std::size_t h = 0; h < mHandles.size(); ++h) z[mHandles[h]] = int(h) == j ? Complex(1) : Complex(0);
  }

  // Multiply-adds of one solve, for the choice of the map.
  std::size_t solveCost() const {
    const std::size_t k = mRemoved.size() + mAdded.size();
    return 2 * mFactor.row.size() + mCouple.size() + 2 * std::size_t(mS->n) * (1 + k);
  }

 private:
  // H(r, c) for a stored lower entry at position p with row r and column c.
  static MS conjIf(const MS& v) {
    if constexpr (std::is_same_v<MS, Complex>) return std::conj(v);
    else return v;
  }

  void factorBase(const std::vector<int>& handleOf) {
    const MeshState& s = *mS;
    const int n = s.n;
    mHasBase = false;
    mColumns.clear();
    if (!mAnalyzed) {
      mMat.resize(n, n);
      mMat.reserve(Eigen::VectorXi::Constant(n, 0));
      std::vector<Eigen::Triplet<MS, int>> t;
      t.reserve(s.row.size());
      for (int c = 0; c < n; ++c)
        for (int p = s.colStart[c]; p < s.colStart[c + 1]; ++p) t.emplace_back(s.row[p], c, (*mBase)[p]);
      mMat.setFromTriplets(t.begin(), t.end());
      mMat.makeCompressed();
      mLdlt.analyzePattern(mMat);
      mAnalyzed = true;
    }
    MS* out = mMat.valuePtr();
    for (int c = 0; c < n; ++c)
      for (int p = s.colStart[c]; p < s.colStart[c + 1]; ++p) {
        const int r = s.row[p];
        out[p] = handleOf[c] >= 0 || handleOf[r] >= 0 ? (r == c ? MS(1) : MS(0)) : (*mBase)[p];
      }
    mLdlt.factorize(mMat);
    if (mLdlt.info() != Eigen::Success) fail(std::string("ARAP handle set leaves ") + mName + " under-determined (the factorization failed)");
    const auto& d = mLdlt.vectorD();
    const auto& perm = mLdlt.permutationP().indices();
    double lo = INFINITY, hi = 0;
    for (int i = 0; i < n; ++i) {
      if (handleOf[i] >= 0) continue;
      const double v = std::real(d[perm[i]]);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (hi > 0 && !(lo > kSingularPivot * hi))
      fail(std::string("ARAP handle set leaves ") + mName + " numerically under-determined (smallest pivot " + std::to_string(lo) + " of " +
           std::to_string(hi) + "): handles too close together?");
    mFactor.copyFrom(mLdlt);
    mInBase.assign(n, 0);
    for (int v = 0; v < n; ++v) mInBase[v] = handleOf[v] >= 0;
    mWork.assign(n, Complex(0));
    mHasBase = true;
  }

  // The cached solve A^-1 x for the border column of a removed (kind 0) or added (kind 1) vertex.
  const std::vector<Complex>& column(int vertex, int kind) {
    const long key = long(vertex) * 2 + kind;
    auto it = std::find_if(mColumns.begin(), mColumns.end(), [&](const auto& c) { return c.first == key; });
    if (it != mColumns.end()) return it->second;
    const MeshState& s = *mS;
    std::vector<Complex> x(s.n, Complex(0));
    if (kind == 1) {
      x[vertex] = 1.0;
    } else {  // H(i, vertex) for the base's free rows i
      for (int c = 0; c < s.n; ++c)
        for (int p = s.colStart[c]; p < s.colStart[c + 1]; ++p) {
          const int r = s.row[p];
          if (c == vertex && r != c && !mInBase[r]) x[r] = (*mBase)[p];
          else if (r == vertex && r != c && !mInBase[c]) x[c] = conjIf((*mBase)[p]);
        }
    }
    mFactor.solve(x.data(), mWork.data());
    mColumns.emplace_back(key, std::move(x));
    return mColumns.back().second;
  }

  // Builds the border against the base for `ids`; false when its Schur complement is nearly
  // singular (then a fresh base is needed).
  bool update(const std::vector<int>& ids, const std::vector<int>& handleOf) {
    const MeshState& s = *mS;
    const int n = s.n;
    mHandles = ids;
    mRemoved.clear();
    mAdded.clear();
    mAddedHandle.clear();
    std::vector<int> removedIndex(n, -1);
    for (int v = 0; v < n; ++v) {
      if (mInBase[v] && handleOf[v] < 0) {
        removedIndex[v] = int(mRemoved.size());
        mRemoved.push_back(v);
      } else if (!mInBase[v] && handleOf[v] >= 0) {
        mAdded.push_back(v);
        mAddedHandle.push_back(handleOf[v]);
      }
    }
    const int nr = int(mRemoved.size()), k = nr + int(mAdded.size());
    // Couplings to the handles fixed in both (kept): -H(i, h) into the base's free rows and
    // into the removed rows; the border H(r, i) between removed vertices and free rows.
    mCouple.clear();
    mCoupleR.clear();
    mBorder.clear();
    std::vector<Complex> D(std::size_t(std::max(nr, 1)) * std::max(nr, 1), Complex(0));
    auto pair = [&](int i, int j, const MS& hij) {  // i != j, H(i, j)
      const bool keptJ = mInBase[j] && handleOf[j] >= 0;
      if (keptJ && !mInBase[i]) mCouple.push_back({i, handleOf[j], MS(-hij)});
      if (keptJ && removedIndex[i] >= 0) mCoupleR.push_back({removedIndex[i], handleOf[j], MS(-hij)});
      if (removedIndex[i] >= 0 && !mInBase[j]) mBorder.push_back({removedIndex[i], j, hij});
      if (removedIndex[i] >= 0 && removedIndex[j] >= 0) D[std::size_t(removedIndex[i]) * nr + removedIndex[j]] = toC(hij);
    };
    for (int c = 0; c < n; ++c)
      for (int p = s.colStart[c]; p < s.colStart[c + 1]; ++p) {
        const int r = s.row[p];
        const MS v = (*mBase)[p];
        if (r == c) {
          if (removedIndex[r] >= 0) D[std::size_t(removedIndex[r]) * nr + removedIndex[r]] = toC(v);
          continue;
        }
        pair(r, c, v);
        pair(c, r, conjIf(v));
      }
    // Y = A^-1 X, row by row, and the Schur complement D - X^H Y.
    mY.assign(std::size_t(n) * k, Complex(0));
    for (int j = 0; j < k; ++j) {
      const std::vector<Complex>& col = j < nr ? column(mRemoved[j], 0) : column(mAdded[j - nr], 1);
      for (int i = 0; i < n; ++i) mY[std::size_t(i) * k + j] = col[i];
    }
    // Columns of base vertices stay valid with the base; those of added ones while added.
    std::erase_if(mColumns, [&](const auto& c) {
      const int v = int(c.first / 2);
      return c.first % 2 == 1 && !(handleOf[v] >= 0 && !mInBase[v]);
    });
    std::vector<Complex> schur(std::size_t(k) * k, Complex(0));
    for (int a = 0; a < nr; ++a)
      for (int b = 0; b < nr; ++b) schur[std::size_t(a) * k + b] = D[std::size_t(a) * nr + b];
    for (const auto& e : mBorder)
      for (int j = 0; j < k; ++j) schur[std::size_t(e.r) * k + j] -= mul(toC(e.c), mY[std::size_t(e.i) * k + j]);
    for (int a = 0; a < int(mAdded.size()); ++a)
      for (int j = 0; j < k; ++j) schur[std::size_t(nr + a) * k + j] -= mY[std::size_t(mAdded[a]) * k + j];
    if (k > 0 && !mLu.factor(std::move(schur), k)) return false;
    mT.assign(std::max(k, 1), Complex(0));
    return true;
  }

  static Complex toC(const MS& v) { return Complex(v); }

  struct Coupling {
    int row, handle;
    MS c;
  };
  struct Border {
    int r, i;
    MS c;  // H(removed r, free i)
  };

  const MeshState* mS = nullptr;
  const std::vector<MS>* mBase = nullptr;
  const char* mName = "";
  SparseOf<MS> mMat;
  Eigen::SimplicialLDLT<SparseOf<MS>, Eigen::Lower> mLdlt;
  bool mAnalyzed = false;
  // The base: its handle set and factor, and solves against it cached by border column.
  bool mHasBase = false;
  std::vector<char> mInBase;
  Factor<MS> mFactor;
  std::vector<std::pair<long, std::vector<Complex>>> mColumns;
  // The current set against the base.
  bool mPrepared = false;
  std::vector<int> mHandles, mRemoved, mAdded, mAddedHandle;
  std::vector<Coupling> mCouple, mCoupleR;
  std::vector<Border> mBorder;
  std::vector<Complex> mY;  // n x k, row by row
  DenseLu mLu;
  std::vector<Complex> mT, mWork;
};

}  // namespace

struct ArapDeformer::Impl {
  ArapOptions options;
  std::unique_ptr<MeshState> m;
  // The handle set.
  std::vector<int> handles;
  std::vector<Vec2> targets;
  std::vector<int> handleOf;  // vertex -> its handle index, or -1
  bool factored = false;
  StepSolver<Complex> step1;
  StepSolver<double> step2;
  bool useMap = false;
  std::vector<Complex> map;  // n x handles, row by row: step 1's z = map q
  // Work buffers for a drag.
  std::vector<Complex> q, z, b2;

  void requireMesh(const char* what) const {
    if (!m) fail(std::string("ARAP ") + what + ": no mesh set (call setMesh first)");
  }
  void checkHandles(const std::vector<int>& ids) const;
  void factor(const std::vector<int>& ids);  // on a throw nothing is factored
  void apply(std::vector<int> ids, std::vector<Vec2> newTargets);
};

namespace {

std::unique_ptr<MeshState> buildMesh(const Mesh2& mesh) {
  validateMesh(mesh);
  const int n = int(mesh.vertices.size());
  const int nt = int(mesh.triangles.size());
  auto s = std::make_unique<MeshState>();
  s->mesh = mesh;
  s->n = n;

  // Parts joined by edges: union-find over triangles sharing an edge.
  std::vector<int> parent(nt);
  std::iota(parent.begin(), parent.end(), 0);
  auto findRoot = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  {
    struct E {
      int a, b, t;
    };
    std::vector<E> edges;
    edges.reserve(3 * std::size_t(nt));
    for (int t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) {
        const int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
        edges.push_back({std::min(a, b), std::max(a, b), t});
      }
    std::sort(edges.begin(), edges.end(), [](const E& x, const E& y) { return x.a != y.a ? x.a < y.a : (x.b != y.b ? x.b < y.b : x.t < y.t); });
    for (std::size_t i = 1; i < edges.size(); ++i)
      if (edges[i].a == edges[i - 1].a && edges[i].b == edges[i - 1].b) parent[findRoot(edges[i].t)] = findRoot(edges[i - 1].t);
  }
  s->triPart.resize(nt);
  std::vector<int> partOfRoot(nt, -1);
  for (int t = 0; t < nt; ++t) {
    const int r = findRoot(t);
    if (partOfRoot[r] < 0) {
      partOfRoot[r] = s->partCount++;
      s->partFirstTriangle.push_back(t);
      s->partTriangleCount.push_back(0);
    }
    s->triPart[t] = partOfRoot[r];
    ++s->partTriangleCount[partOfRoot[r]];
  }
  {
    std::vector<std::vector<int>> vp(n);
    for (int t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) {
        auto& l = vp[mesh.triangles[t][k]];
        if (std::find(l.begin(), l.end(), s->triPart[t]) == l.end()) l.push_back(s->triPart[t]);
      }
    s->vertexPartStart.assign(n + 1, 0);
    for (int i = 0; i < n; ++i) s->vertexPartStart[i + 1] = s->vertexPartStart[i] + int(vp[i].size());
    s->vertexParts.reserve(s->vertexPartStart[n]);
    for (int i = 0; i < n; ++i) s->vertexParts.insert(s->vertexParts.end(), vp[i].begin(), vp[i].end());
  }

  // Both matrices, lower triangle: entry (r, c) with r >= c.
  std::vector<Eigen::Triplet<Complex, int>> t1;
  std::vector<Eigen::Triplet<double, int>> t2;
  t1.reserve(9 * 3 * std::size_t(nt));
  t2.reserve(6 * std::size_t(nt));
  s->fitWeight.resize(nt);
  s->rhsWeight.resize(nt);
  for (int t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    Complex p[3];
    for (int k = 0; k < 3; ++k) p[k] = toComplex(mesh.vertices[tri[k]]);
    for (int e = 0; e < 3; ++e) {
      const int ia = e, ib = (e + 1) % 3, ic = (e + 2) % 3;
      const Complex w = (p[ic] - p[ia]) / (p[ib] - p[ia]);
      // e = alpha_a z_a + alpha_b z_b + alpha_c z_c; H_kl += conj(alpha_k) alpha_l.
      const Complex alpha[3] = {w - 1.0, -w, 1.0};
      const int local[3] = {ia, ib, ic};
      for (int x = 0; x < 3; ++x)
        for (int y = 0; y < 3; ++y) {
          const int r = tri[local[x]], c = tri[local[y]];
          if (r >= c) t1.emplace_back(r, c, std::conj(alpha[x]) * alpha[y]);
        }
    }
    const Complex centroid = (p[0] + p[1] + p[2]) / 3.0;
    for (int k = 0; k < 3; ++k) {
      s->fitWeight[t][k] = std::conj(p[k] - centroid);
      s->rhsWeight[t][k] = 3.0 * (p[k] - centroid);
      t2.emplace_back(tri[k], tri[k], 2.0);
      const int a = tri[k], b = tri[(k + 1) % 3];
      t2.emplace_back(std::max(a, b), std::min(a, b), -1.0);
    }
  }
  CMat a1(n, n);
  a1.setFromTriplets(t1.begin(), t1.end());
  a1.makeCompressed();
  RMat a2(n, n);
  a2.setFromTriplets(t2.begin(), t2.end());
  a2.makeCompressed();
  // The two patterns are the same (the lower triangle of the edge graph plus the diagonal).
  if (a1.nonZeros() != a2.nonZeros() || !std::equal(a1.innerIndexPtr(), a1.innerIndexPtr() + a1.nonZeros(), a2.innerIndexPtr()))
    throw Error(ErrorCode::Internal, "ARAP: the step-1 and step-2 patterns differ");
  s->colStart.assign(a1.outerIndexPtr(), a1.outerIndexPtr() + n + 1);
  s->row.assign(a1.innerIndexPtr(), a1.innerIndexPtr() + a1.nonZeros());
  s->base1.assign(a1.valuePtr(), a1.valuePtr() + a1.nonZeros());
  s->base2.assign(a2.valuePtr(), a2.valuePtr() + a2.nonZeros());
  return s;
}

}  // namespace

void ArapDeformer::Impl::checkHandles(const std::vector<int>& ids) const {
  const MeshState& s = *m;
  std::vector<int> seen(s.n, -1);
  for (int k = 0; k < int(ids.size()); ++k) {
    const int v = ids[k];
    if (v < 0 || v >= s.n) fail("ARAP handle " + std::to_string(k) + " is vertex " + std::to_string(v) + ", out of [0, " + std::to_string(s.n) + ")");
    if (seen[v] >= 0) fail("ARAP handles " + std::to_string(seen[v]) + " and " + std::to_string(k) + " are the same vertex " + std::to_string(v));
    seen[v] = k;
  }
  if (ids.size() < 2)
    fail("ARAP needs at least 2 handles (with " + std::to_string(ids.size()) +
         " the rotation and scale of step 1 are free), got " + std::to_string(ids.size()));
  // Pin the parts: by their own handles, then by vertices shared with pinned parts.
  std::vector<Pins> pins(s.partCount);
  for (int v : ids)
    for (int p = s.vertexPartStart[v]; p < s.vertexPartStart[v + 1]; ++p) pins[s.vertexParts[p]].add(s.mesh.vertices[v]);
  if (s.partCount > 1) {
    std::vector<char> pinned(s.partCount, 0);
    bool changed = true;
    for (int c = 0; c < s.partCount; ++c) pinned[c] = pins[c].count >= 2;
    while (changed) {
      changed = false;
      for (int v = 0; v < s.n; ++v) {
        const int b = s.vertexPartStart[v], e = s.vertexPartStart[v + 1];
        if (e - b < 2) continue;
        bool any = false;
        for (int p = b; p < e; ++p) any = any || pinned[s.vertexParts[p]];
        if (!any) continue;
        for (int p = b; p < e; ++p) {
          const int c = s.vertexParts[p];
          if (pinned[c]) continue;
          pins[c].add(s.mesh.vertices[v]);
          if (pins[c].count >= 2) pinned[c] = 1, changed = true;
        }
      }
    }
    for (int c = 0; c < s.partCount; ++c)
      if (!pinned[c])
        fail("ARAP handles pin the mesh part around triangle " + std::to_string(s.partFirstTriangle[c]) + " (" +
             std::to_string(s.partTriangleCount[c]) + " triangles joined to the rest by at most one vertex) by " + std::to_string(pins[c].count) +
             " point" + (pins[c].count == 1 ? "" : "s") + "; each part needs 2 handles at distinct positions (its own or shared vertices)");
  } else if (pins[0].count < 2) {
    fail("ARAP handles all lie at one rest position " + str(pins[0].first) + "; at least 2 distinct positions are needed");
  }
}

void ArapDeformer::Impl::factor(const std::vector<int>& ids) {
  const int n = m->n, h = int(ids.size());
  factored = false;
  step1.clear();
  step2.clear();
  handleOf.assign(n, -1);
  for (int k = 0; k < h; ++k) handleOf[ids[k]] = k;
  // (Side by side on two threads the steps gained nothing on the shared 2-core machine.)
  step1.prepare(ids, handleOf);
  if (options.scaleAdjustment) step2.prepare(ids, handleOf);
  q.assign(h, Complex(0));
  z.assign(n, Complex(0));
  // The map pays when n h complex products cost less than a solve.
  useMap = h <= kMaxMapHandles && std::size_t(n) * h < step1.solveCost();
  if (useMap) {
    map.assign(std::size_t(n) * h, Complex(0));
    for (int k = 0; k < h; ++k) {
      step1.solveUnit(k, z.data());
      for (int i = 0; i < n; ++i) map[std::size_t(i) * h + k] = z[i];
    }
  } else {
    map.clear();
  }
  if (options.scaleAdjustment) b2.assign(n, Complex(0));
  factored = true;
}

// Validates, factors and commits a new handle set; on a throw the previous one is restored.
void ArapDeformer::Impl::apply(std::vector<int> ids, std::vector<Vec2> newTargets) {
  checkHandles(ids);
  const bool hadHandles = factored;
  try {
    factor(ids);
  } catch (...) {
    if (hadHandles) factor(handles);  // accepted before, so it is accepted again
    else handleOf.assign(m->n, -1);
    throw;
  }
  handles = std::move(ids);
  targets = std::move(newTargets);
}

void validateMesh(const Mesh2& mesh) {
  const int n = int(mesh.vertices.size());
  const int nt = int(mesh.triangles.size());
  if (nt == 0) fail("2D mesh has no triangles");
  for (int i = 0; i < n; ++i)
    if (!finite(mesh.vertices[i])) fail("2D mesh vertex " + std::to_string(i) + " is not finite: " + str(mesh.vertices[i]));
  std::vector<char> used(n, 0);
  for (int t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || tri[k] >= n)
        fail("2D mesh triangle " + std::to_string(t) + " names vertex " + std::to_string(tri[k]) + ", out of [0, " + std::to_string(n) + ")");
      used[tri[k]] = 1;
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      fail("2D mesh triangle " + std::to_string(t) + " repeats a vertex (" + std::to_string(tri[0]) + ", " + std::to_string(tri[1]) + ", " +
           std::to_string(tri[2]) + ")");
    const Vec2 &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
    const Vec2 e0 = b - a, e1 = c - a, e2 = c - b;
    const double cross = std::abs(e0.x() * e1.y() - e0.y() * e1.x());
    const double longest = std::max({e0.squaredNorm(), e1.squaredNorm(), e2.squaredNorm()});
    if (!(cross > 1e-12 * longest))
      fail("2D mesh triangle " + std::to_string(t) + " has zero area (vertices " + std::to_string(tri[0]) + ", " + std::to_string(tri[1]) +
           ", " + std::to_string(tri[2]) + " at " + str(a) + ", " + str(b) + ", " + str(c) + ")");
  }
  for (int i = 0; i < n; ++i)
    if (!used[i]) fail("2D mesh vertex " + std::to_string(i) + " belongs to no triangle");
}

ArapDeformer::ArapDeformer(const ArapOptions& options) : mImpl(std::make_unique<Impl>()) { mImpl->options = options; }
ArapDeformer::~ArapDeformer() = default;
ArapDeformer::ArapDeformer(ArapDeformer&&) noexcept = default;
ArapDeformer& ArapDeformer::operator=(ArapDeformer&&) noexcept = default;

void ArapDeformer::setMesh(const Mesh2& mesh) {
  auto s = buildMesh(mesh);
  Impl& d = *mImpl;
  d.m = std::move(s);
  d.step1.reset(d.m.get(), &d.m->base1, "step 1");
  d.step2.reset(d.m.get(), &d.m->base2, "step 2");
  d.handles.clear();
  d.targets.clear();
  d.handleOf.assign(d.m->n, -1);
  d.factored = false;
}

const Mesh2& ArapDeformer::mesh() const {
  static const Mesh2 kEmpty;
  return mImpl->m ? mImpl->m->mesh : kEmpty;
}

void ArapDeformer::setOptions(const ArapOptions& options) {
  Impl& d = *mImpl;
  d.options = options;
  if (d.factored && options.scaleAdjustment && !d.step2.prepared()) {
    d.step2.prepare(d.handles, d.handleOf);
    d.b2.assign(d.m->n, Complex(0));
  }
}

const ArapOptions& ArapDeformer::options() const { return mImpl->options; }

void ArapDeformer::setHandles(std::vector<int> vertexIds) {
  Impl& d = *mImpl;
  d.requireMesh("setHandles");
  // Validate before reading rest positions for the targets.
  d.checkHandles(vertexIds);
  std::vector<Vec2> t;
  t.reserve(vertexIds.size());
  for (int v : vertexIds) t.push_back(d.m->mesh.vertices[v]);
  d.apply(std::move(vertexIds), std::move(t));
}

void ArapDeformer::addHandle(int vertexId, const Vec2& target) {
  Impl& d = *mImpl;
  d.requireMesh("addHandle");
  if (!finite(target)) fail("ARAP addHandle: target of vertex " + std::to_string(vertexId) + " is not finite: " + str(target));
  std::vector<int> ids = d.handles;
  std::vector<Vec2> t = d.targets;
  ids.push_back(vertexId);
  t.push_back(target);
  d.apply(std::move(ids), std::move(t));
}

void ArapDeformer::removeHandle(int vertexId) {
  Impl& d = *mImpl;
  d.requireMesh("removeHandle");
  const auto it = std::find(d.handles.begin(), d.handles.end(), vertexId);
  if (it == d.handles.end()) fail("ARAP removeHandle: vertex " + std::to_string(vertexId) + " is no handle");
  const std::size_t k = std::size_t(it - d.handles.begin());
  std::vector<int> ids = d.handles;
  std::vector<Vec2> t = d.targets;
  ids.erase(ids.begin() + k);
  t.erase(t.begin() + k);
  d.apply(std::move(ids), std::move(t));
}

void ArapDeformer::moveHandle(int vertexId, const Vec2& target) {
  Impl& d = *mImpl;
  const auto it = std::find(d.handles.begin(), d.handles.end(), vertexId);
  if (it == d.handles.end()) fail("ARAP moveHandle: vertex " + std::to_string(vertexId) + " is no handle");
  if (!finite(target)) fail("ARAP moveHandle: target of vertex " + std::to_string(vertexId) + " is not finite: " + str(target));
  d.targets[std::size_t(it - d.handles.begin())] = target;
}

void ArapDeformer::clearHandles() {
  Impl& d = *mImpl;
  d.handles.clear();
  d.targets.clear();
  if (d.m) d.handleOf.assign(d.m->n, -1);
  d.factored = false;
  d.step1.clear();
  d.step2.clear();
}

const std::vector<int>& ArapDeformer::handles() const { return mImpl->handles; }
const std::vector<Vec2>& ArapDeformer::handleTargets() const { return mImpl->targets; }

void ArapDeformer::deform(const std::vector<Vec2>& handleTargets, std::vector<Vec2>& out) {
  Impl& d = *mImpl;
  if (!d.factored) fail("ARAP deform: no handles set");
  if (handleTargets.size() != d.handles.size())
    fail("ARAP deform: " + std::to_string(handleTargets.size()) + " targets for " + std::to_string(d.handles.size()) + " handles");
  for (std::size_t k = 0; k < handleTargets.size(); ++k)
    if (!finite(handleTargets[k])) fail("ARAP deform: target " + std::to_string(k) + " is not finite: " + str(handleTargets[k]));
  std::copy(handleTargets.begin(), handleTargets.end(), d.targets.begin());
  deform(out);
}

void ArapDeformer::deform(std::vector<Vec2>& out) {
  Impl& d = *mImpl;
  if (!d.factored) fail("ARAP deform: no handles set");
  const MeshState& s = *d.m;
  const int n = s.n, h = int(d.handles.size());
  for (int k = 0; k < h; ++k) d.q[k] = toComplex(d.targets[k]);

  // Step 1.
  Complex* z = d.z.data();
  if (d.useMap) {
    for (int i = 0; i < n; ++i) {
      const Complex* row = d.map.data() + std::size_t(i) * h;
      Complex acc(0);
      for (int k = 0; k < h; ++k) acc += mul(row[k], d.q[k]);
      z[i] = acc;
    }
  } else {
    d.step1.solve(nullptr, d.q.data(), z);
  }

  // Step 2: each triangle's rotation from the step-1 result, then the Laplacian solve.
  const Complex* result = z;
  if (d.options.scaleAdjustment) {
    Complex* b = d.b2.data();
    std::fill(d.b2.begin(), d.b2.end(), Complex(0));
    const int nt = int(s.mesh.triangles.size());
    for (int t = 0; t < nt; ++t) {
      const auto& tri = s.mesh.triangles[t];
      const auto& fw = s.fitWeight[t];
      const Complex a = mul(fw[0], z[tri[0]]) + mul(fw[1], z[tri[1]]) + mul(fw[2], z[tri[2]]);
      const double len = std::sqrt(a.real() * a.real() + a.imag() * a.imag());
      const Complex rot = len > 0 && std::isfinite(len) ? Complex(a.real() / len, a.imag() / len) : Complex(1.0);
      const auto& rw = s.rhsWeight[t];
      for (int k = 0; k < 3; ++k) b[tri[k]] += mul(rot, rw[k]);
    }
    // z (step 1, read only for b) takes the result.
    d.step2.solve(b, d.q.data(), z);
  }

  out.resize(n);
  for (int i = 0; i < n; ++i) out[i] = Vec2(result[i].real(), result[i].imag());
  for (int k = 0; k < h; ++k) out[d.handles[k]] = d.targets[k];
}

std::vector<Vec2> arapDeform(const Mesh2& mesh, const std::vector<int>& handles, const std::vector<Vec2>& targets, const ArapOptions& options) {
  ArapDeformer deformer(options);
  deformer.setMesh(mesh);
  deformer.setHandles(handles);
  std::vector<Vec2> out;
  deformer.deform(targets, out);
  return out;
}

}  // namespace cutaway::deform
