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
#include <type_traits>

namespace grt {

inline constexpr std::size_t reduction_block_size = 1024;

/// The number of blocks of [0, n).
KOKKOS_INLINE_FUNCTION std::size_t reduction_block_count(std::size_t n) {
  return (n + reduction_block_size - 1) / reduction_block_size;
}

/// fold(i, acc) for the entries i of block `block` of [0, n), in increasing order: the order
/// within a block of every deterministic reduction (also kernels/stencil_team.hpp's).
template <class Acc, class Fold>
KOKKOS_INLINE_FUNCTION void fold_block(std::size_t block, std::size_t n, const Fold& fold, Acc& acc) {
  const std::size_t begin = block * reduction_block_size;
  const std::size_t end = begin + reduction_block_size < n ? begin + reduction_block_size : n;
  for (std::size_t i = begin; i < end; ++i) fold(i, acc);
}

/// Folds fold(i, acc) for i in [0, n) into an Acc, in a fixed order: each block of
/// reduction_block_size entries from a value-initialised Acc, in parallel across blocks, then the
/// blocks joined in block order on the host. For several sums and maxima in one pass. Acc is an
/// arithmetic type, joined by +, or trivially copyable, its default value the identity of
/// `void join(const Acc&)`; `fold` is device-callable. (A View of a struct costs a kernel launch
/// when it is freed, so a plain sum keeps its block sums as doubles.)
/// `block_values` is scratch, grown as needed (it may be reused from call to call).
template <class ExecSpace, class Acc, class Fold>
Acc deterministic_fold(const std::string& label, std::size_t n, Fold fold,
                       Kokkos::View<Acc*, typename ExecSpace::memory_space>& block_values) {
  const std::size_t blocks = reduction_block_count(n);
  if (block_values.extent(0) < blocks)
    block_values = Kokkos::View<Acc*, typename ExecSpace::memory_space>(
        Kokkos::view_alloc(label, Kokkos::WithoutInitializing), blocks);
  auto values = block_values;
  Kokkos::parallel_for(
      label, Kokkos::RangePolicy<ExecSpace>(0, blocks), KOKKOS_LAMBDA(const std::size_t b) {
        Acc acc{};
        fold_block(b, n, fold, acc);
        values(b) = acc;
      });
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), block_values);
  Acc total{};
  for (std::size_t b = 0; b < blocks; ++b) {
    if constexpr (std::is_arithmetic_v<Acc>)
      total += host(b);
    else
      total.join(host(b));
  }
  return total;
}

/// Sum of term(i) for i in [0, n), in a fixed order. `term` is a device-callable functor.
template <class ExecSpace, class Term>
double deterministic_sum(const char* label, std::size_t n, Term term) {
  Kokkos::View<double*, typename ExecSpace::memory_space> block_sums;
  return deterministic_fold<ExecSpace>(
      label, n, KOKKOS_LAMBDA(const std::size_t i, double& acc) { acc += term(i); }, block_sums);
}

/// Dot product of two rank-1 Views of equal extent.
template <class ExecSpace, class ViewA, class ViewB>
double dot(const ViewA& a, const ViewB& b) {
  return deterministic_sum<ExecSpace>(
      "grt::dot", a.extent(0), KOKKOS_LAMBDA(const std::size_t i) { return double(a(i)) * double(b(i)); });
}

}  // namespace grt
