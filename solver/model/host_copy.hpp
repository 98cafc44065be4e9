#pragma once
// Copies between device Views and row-major host vectors, whatever the View's layout
// (grain vectors View<Real*[2]> are LayoutLeft on CUDA; files and snapshots are row-major).

#include <Kokkos_Core.hpp>

#include <vector>

namespace grt {

template <class T, class View>
std::vector<T> to_host_rows(const View& view) {
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), view);
  std::vector<T> values(host.size());
  if constexpr (View::rank == 1) {
    for (std::size_t i = 0; i < host.extent(0); ++i) values[i] = host(i);
  } else {
    const std::size_t columns = host.extent(1);
    for (std::size_t i = 0; i < host.extent(0); ++i)
      for (std::size_t d = 0; d < columns; ++d) values[i * columns + d] = host(i, d);
  }
  return values;
}

template <class View, class T>
void from_host_rows(const View& view, const std::vector<T>& values) {
  auto host = Kokkos::create_mirror_view(view);
  if constexpr (View::rank == 1) {
    for (std::size_t i = 0; i < host.extent(0); ++i) host(i) = values[i];
  } else {
    const std::size_t columns = host.extent(1);
    for (std::size_t i = 0; i < host.extent(0); ++i)
      for (std::size_t d = 0; d < columns; ++d) host(i, d) = values[i * columns + d];
  }
  Kokkos::deep_copy(view, host);
}

}  // namespace grt
