#pragma once
// The one place where Kokkos 3.4 and Kokkos 4.x/5.x differ for us (see shared KOKKOS.md).
// Kernels include this header instead of spelling version-dependent names themselves.

#include <Kokkos_Core.hpp>

#include <type_traits>

#include "kernels/types/math_constants.hpp"

namespace grt {

#if KOKKOS_VERSION >= 30700
namespace math = ::Kokkos;
#else
namespace math = ::Kokkos::Experimental;
#endif

template <class T>
KOKKOS_INLINE_FUNCTION constexpr T min_of(T a, T b) {
  return b < a ? b : a;
}

template <class T>
KOKKOS_INLINE_FUNCTION constexpr T max_of(T a, T b) {
  return a < b ? b : a;
}

template <class T>
KOKKOS_INLINE_FUNCTION constexpr T clamp_to(T x, T lo, T hi) {
  return x < lo ? lo : (hi < x ? hi : x);
}

/// |x|; for floating-point x by clearing the sign bit, which compilers do not turn into a
/// data-dependent branch (as they may the comparison).
template <class T>
KOKKOS_INLINE_FUNCTION T abs_of(T x) {
  if constexpr (std::is_floating_point_v<T>)
    return math::fabs(x);
  else
    return x < T(0) ? -x : x;
}

}  // namespace grt
