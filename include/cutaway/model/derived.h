#pragma once
/// Derived data of a Region: what an operation computed from the region's content and keeps for
/// the next one (a surface-extraction cache, the whole solid's surface while parts are hidden;
/// next, distance fields, particles, solid textures). It is recomputable, so it is not content:
/// Model::digest() ignores it. Entries are immutable values behind shared pointers, keyed by
/// their type, so a copied Region (an undo snapshot) shares them and undo recomputes nothing.
/// A module keeps its own kinds of derived data in its own types; the model knows none of them.

#include <algorithm>
#include <memory>
#include <typeindex>
#include <vector>

#include "cutaway/geometry/mesh.h"
#include "cutaway/hash.h"

namespace cutaway::model {

class DerivedData {
 public:
  /// The entry of type T, or null when there is none.
  template <class T>
  std::shared_ptr<const T> get() const {
    const auto it = find(typeid(T));
    return it != mEntries.end() && it->type == typeid(T) ? std::static_pointer_cast<const T>(it->value) : nullptr;
  }
  /// Sets the entry of type T; a null `value` removes it.
  template <class T>
  void set(std::shared_ptr<const T> value) {
    const auto it = find(typeid(T));
    const bool present = it != mEntries.end() && it->type == typeid(T);
    if (!value) {
      if (present) mEntries.erase(it);
      return;
    }
    Entry entry{typeid(T), std::move(value), nullptr};
    if constexpr (requires(const T& t, Digest& d) { t.digest(d); })
      entry.digest = [](const void* p, Digest& d) { static_cast<const T*>(p)->digest(d); };
    if (present)
      *it = std::move(entry);
    else
      mEntries.insert(it, std::move(entry));
  }
  /// Removes the entry of type T, if any.
  template <class T>
  void reset() {
    set<T>(nullptr);
  }
  bool empty() const { return mEntries.empty(); }
  std::size_t size() const { return mEntries.size(); }
  void clear() { mEntries.clear(); }
  /// Digest of the entries whose type has `void digest(Digest&) const` (for tests that need
  /// derived data bit-identical, e.g. after undo); the others count by presence only.
  void digest(Digest& d) const;

 private:
  struct Entry {
    std::type_index type;
    std::shared_ptr<const void> value;
    void (*digest)(const void*, Digest&);
  };
  // Sorted by type, so the digest does not depend on the order entries were set in.
  std::vector<Entry>::iterator find(std::type_index type) {
    return std::lower_bound(mEntries.begin(), mEntries.end(), type, [](const Entry& e, std::type_index t) { return e.type < t; });
  }
  std::vector<Entry>::const_iterator find(std::type_index type) const {
    return std::lower_bound(mEntries.begin(), mEntries.end(), type, [](const Entry& e, std::type_index t) { return e.type < t; });
  }
  std::vector<Entry> mEntries;
};

/// Derived: the surface of a region's whole stored volume while parts of it are deactivated
/// (owada2003 section 3.3); renderers draw its silhouette as broken lines.
struct GhostSurface {
  geometry::Mesh mesh;
  void digest(Digest& d) const;
};

}  // namespace cutaway::model
