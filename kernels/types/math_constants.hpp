#pragma once
// Mathematical constants for host and device code alike (Kokkos 3.4 has no Kokkos::numbers).

namespace grt {

inline constexpr double pi = 3.14159265358979323846;

}  // namespace grt
