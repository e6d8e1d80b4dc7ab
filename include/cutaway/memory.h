#pragma once
/// Fresh memory without a page fault per page. On a virtual machine the first write to each
/// 4 KiB page of a new buffer traps into the kernel; for the megabytes of a cap texture that
/// costs more than computing it (measured: 25 to 30 ms for 6 MB). These map a buffer's pages
/// in one system call instead.

#include <cstddef>
#include <vector>

namespace cutaway {

/// Maps every page of [data, data + bytes) writable now (Linux MADV_POPULATE_WRITE, 5.14 and
/// later), asking for transparent huge pages on its 2 MiB-aligned part first (MADV_HUGEPAGE).
/// A no-op where the system lacks them; never fails.
void prefault(void* data, std::size_t bytes);

/// v.resize(n), mapping newly allocated storage in one call before it is first written.
template <class T>
void resizePrefaulted(std::vector<T>& v, std::size_t n) {
  if (n > v.capacity()) {
    v.reserve(n);
    prefault(v.data(), v.capacity() * sizeof(T));
  }
  v.resize(n);
}

/// v.reserve(n), mapping newly allocated storage in one call before it is first written.
template <class T>
void reservePrefaulted(std::vector<T>& v, std::size_t n) {
  if (n > v.capacity()) {
    v.reserve(n);
    prefault(v.data(), v.capacity() * sizeof(T));
  }
}

}  // namespace cutaway
