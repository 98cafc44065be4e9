#pragma once
// Stable bucket sort of item indices: the CSR layout that cell binning (grains by cell) and
// contact colouring (contacts by colour) both need.
//
// offset(b) .. offset(b+1) indexes sorted, which lists the items of bucket b in increasing item
// index. The result is unique, so it is deterministic whatever the thread count: counts use
// integer atomics, and the order comes from sorting the unique keys bucket·n + item.

#include <Kokkos_Core.hpp>
#include <Kokkos_Sort.hpp>

#include <cstdint>
#include <string>

namespace grt {

/// Turns per-item counts into CSR offsets in place: on entry offset(k+1) holds the count of
/// item k and offset(0) is 0; on exit offset(k) is the sum of the counts before k. Returns the
/// total, offset(last).
template <class ExecSpace>
int counts_to_offsets(const Kokkos::View<int*, typename ExecSpace::memory_space>& offset) {
  Kokkos::parallel_scan(
      "grt::counts_to_offsets", Kokkos::RangePolicy<ExecSpace>(0, offset.extent(0)),
      KOKKOS_LAMBDA(const int k, int& partial, const bool final) {
        partial += offset(k);
        if (final) offset(k) = partial;
      });
  int total = 0;
  Kokkos::deep_copy(total, Kokkos::subview(offset, offset.extent(0) - 1));
  return total;
}

/// Sorts the items 0..n-1 by bucket(item), from 0 to one less than the buckets, which are as many
/// as `offset` has entries minus one. `sorted` needs at least n entries; `bucket` is read in its
/// first n entries.
template <class ExecSpace, class Buckets>
void bucket_sort(const Buckets& bucket, int n, const Kokkos::View<int*, typename ExecSpace::memory_space>& offset,
                 const Kokkos::View<int*, typename ExecSpace::memory_space>& sorted) {
  using Policy = Kokkos::RangePolicy<ExecSpace>;
  Kokkos::deep_copy(offset, 0);
  Kokkos::View<std::int64_t*, typename ExecSpace::memory_space> keys(
      Kokkos::view_alloc(std::string("bucket_keys"), Kokkos::WithoutInitializing), n);
  Kokkos::parallel_for(
      "grt::bucket_sort::count", Policy(0, n), KOKKOS_LAMBDA(const int i) {
        const int b = bucket(i);
        keys(i) = std::int64_t(b) * n + i;
        Kokkos::atomic_fetch_add(&offset(b + 1), 1);
      });
  counts_to_offsets<ExecSpace>(offset);
  if (n > 0) Kokkos::sort(keys);
  Kokkos::parallel_for(
      "grt::bucket_sort::order", Policy(0, n), KOKKOS_LAMBDA(const int k) { sorted(k) = int(keys(k) % n); });
}

}  // namespace grt
