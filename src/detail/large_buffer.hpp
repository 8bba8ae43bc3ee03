#pragma once
// Buffers of millions of entries (the optimizer at 10^6 control points holds
// ~800 MB in a few dozen vectors). On this kind of machine (a virtual one)
// every first touch of a 4 KiB page is a fault costing ~14 us: 100 MB took
// 360 ms to fill, 12 ms on transparent huge pages. The kernel gives those
// only to regions advised with MADV_HUGEPAGE (THP mode "madvise", Debian's
// default), and only before the first touch, so such buffers are reserved,
// advised and then filled.
#include <cstddef>
#include <vector>

namespace tpsmooth::detail {

// Asks for transparent huge pages on the 2 MiB-aligned part of [p, p + bytes)
// (Linux; a no-op elsewhere and below 4 MiB). Never fails: a refusal only
// leaves the region on normal pages.
void advise_huge_pages(void* p, std::size_t bytes);

// Makes room for n entries in v; nothing changes when it has the room. When
// the storage must grow, n + n / 4 entries are reserved (room for the few
// percent a refinement adds) and advised before their first touch; v keeps
// its entries, or with `discard` (the caller overwrites them all) is freed
// first and left empty, which keeps two copies from being held at once.
// Resize or assign v next.
template <class T>
void reserve_large(std::vector<T>& v, std::size_t n, bool discard) {
    if (v.capacity() >= n) return;
    if (discard) std::vector<T>().swap(v);
    std::vector<T> grown;
    grown.reserve(n + n / 4);
    advise_huge_pages(grown.data(), grown.capacity() * sizeof(T));
    grown.assign(v.begin(), v.end());
    v.swap(grown);
}

// A copy of v; from 4 MiB up in storage advised before its first touch (a
// plain copy of a 10^6-point spline's control points and knots faulted in
// 8 000 pages of 4 KiB, ~0.1 s on this kind of machine).
template <class T>
std::vector<T> copy_large(const std::vector<T>& v) {
    if (v.size() * sizeof(T) < (std::size_t{4} << 20)) return v;
    std::vector<T> out;
    out.reserve(v.size());
    advise_huge_pages(out.data(), out.capacity() * sizeof(T));
    out.assign(v.begin(), v.end());
    return out;
}

// v resized to n entries of `value` (all of them, not only new ones), its
// storage grown as by reserve_large(v, n, true).
template <class T>
void assign_large(std::vector<T>& v, std::size_t n, const T& value) {
    reserve_large(v, n, true);
    v.assign(n, value);
}

}  // namespace tpsmooth::detail
