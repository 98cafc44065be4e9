#pragma once
// Counting sort of item indices into buckets, for many small buckets (grains by cell): the CSR
// layout offset(b) .. offset(b+1) indexing `sorted`, which lists the items of bucket b in
// increasing item index.
//
// Deterministic whatever the thread count: counts and slots come from integer atomics, so the
// order in which items land in their bucket's segment depends on the threads, but each segment
// is then sorted, and the result is unique. The segment sort is an insertion sort, quadratic in
// a bucket's size: fine for cells that hold a few grains, not for a few huge buckets.

#include <Kokkos_Core.hpp>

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

/// Sorts v(begin .. end) in place by increasing order_of(value): stable, and the cheapest sort
/// for the few entries of a cell or of a grain's contact list.
template <class View, class OrderOf>
KOKKOS_INLINE_FUNCTION void insertion_sort(const View& v, int begin, int end, OrderOf order_of) {
  for (int a = begin + 1; a < end; ++a) {
    const auto item = v(a);
    const auto order = order_of(item);
    int b = a;
    for (; b > begin && order < order_of(v(b - 1)); --b) v(b) = v(b - 1);
    v(b) = item;
  }
}

/// Sorts the items 0..n-1 by bucket(item), from 0 to one less than the buckets, which are as many
/// as `offset` has entries minus one. `sorted` needs at least n entries; `bucket` is read in its
/// first n entries.
template <class ExecSpace, class Buckets>
void bucket_sort(const Buckets& bucket, int n, const Kokkos::View<int*, typename ExecSpace::memory_space>& offset,
                 const Kokkos::View<int*, typename ExecSpace::memory_space>& sorted) {
  using Policy = Kokkos::RangePolicy<ExecSpace>;
  const int buckets = int(offset.extent(0)) - 1;
  Kokkos::deep_copy(offset, 0);
  Kokkos::parallel_for(
      "grt::bucket_sort::count", Policy(0, n),
      KOKKOS_LAMBDA(const int i) { Kokkos::atomic_fetch_add(&offset(bucket(i) + 1), 1); });
  counts_to_offsets<ExecSpace>(offset);
  Kokkos::View<int*, typename ExecSpace::memory_space> cursor(
      Kokkos::view_alloc(std::string("bucket_cursor"), Kokkos::WithoutInitializing), buckets);
  Kokkos::deep_copy(cursor, Kokkos::subview(offset, Kokkos::make_pair(0, buckets)));
  Kokkos::parallel_for(
      "grt::bucket_sort::place", Policy(0, n),
      KOKKOS_LAMBDA(const int i) { sorted(Kokkos::atomic_fetch_add(&cursor(bucket(i)), 1)) = i; });
  Kokkos::parallel_for(
      "grt::bucket_sort::order", Policy(0, buckets),
      KOKKOS_LAMBDA(const int b) { insertion_sort(sorted, offset(b), offset(b + 1), [](const int i) { return i; }); });
}

}  // namespace grt
