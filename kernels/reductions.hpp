#pragma once
// Deterministic reductions: the result is bit-identical for any thread count and between runs.
//
// Kokkos' own parallel_reduce splits the range by thread count, so the order of floating-point
// additions (and the rounded result) changes with the number of threads. Here the range is cut
// into fixed blocks of `block_size` entries; each block is summed sequentially, in parallel
// across blocks, and the block sums are then added sequentially in block order.

#include <Kokkos_Core.hpp>

#include <cstddef>
#include <string>

namespace grt {

inline constexpr std::size_t reduction_block_size = 1024;

/// Sum of term(i) for i in [0, n), in a fixed order. `term` is a device-callable functor.
template <class ExecSpace, class Term>
double deterministic_sum(const char* label, std::size_t n, Term term) {
  const std::size_t blocks = (n + reduction_block_size - 1) / reduction_block_size;
  Kokkos::View<double*, typename ExecSpace::memory_space> block_sums(
      Kokkos::view_alloc(std::string(label), Kokkos::WithoutInitializing), blocks);
  Kokkos::parallel_for(
      label, Kokkos::RangePolicy<ExecSpace>(0, blocks), KOKKOS_LAMBDA(const std::size_t b) {
        const std::size_t begin = b * reduction_block_size;
        const std::size_t end = begin + reduction_block_size < n ? begin + reduction_block_size : n;
        double s = 0.0;
        for (std::size_t i = begin; i < end; ++i) s += term(i);
        block_sums(b) = s;
      });
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), block_sums);
  double total = 0.0;
  for (std::size_t b = 0; b < blocks; ++b) total += host(b);
  return total;
}

/// Dot product of two rank-1 Views of equal extent.
template <class ExecSpace, class ViewA, class ViewB>
double dot(const ViewA& a, const ViewB& b) {
  return deterministic_sum<ExecSpace>(
      "grt::dot", a.extent(0), KOKKOS_LAMBDA(const std::size_t i) { return double(a(i)) * double(b(i)); });
}

}  // namespace grt
