#pragma once
// The stencil and grid-transfer kernels run on one backend from host data, for the tests:
// each function copies its inputs to the device, runs one kernel and copies the result back.
// (Free functions: device lambdas may not live in gtest's private TestBody.)

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>

#include "kernels/stencil.hpp"
#include "kernels/stencil_transfer.hpp"
#include "node_fields.hpp"

namespace grt::test {

template <class Space>
using DeviceField = NodeFieldDouble<typename Space::memory_space>;

inline double host_dot(const HostField& a, const HostField& b) {
  double s = 0.0;
  for (std::size_t k = 0; k < a.values.size(); ++k) s += a.values[k] * b.values[k];
  return s;
}

inline double relative_difference(const HostField& a, const HostField& b) {
  return max_difference(a, b) / std::max(max_abs(b), 1e-300);
}

template <class Space>
HostField apply_on(const HostOperator& h, const HostField& x) {
  using Mem = typename Space::memory_space;
  DeviceField<Space> y("y", h.ny, h.nx);
  apply_operator<Space>(operator_to_device<Mem>(h), to_device<double, Mem>(x), y);
  return to_host(y);
}

template <class Space>
HostField residual_on(const HostOperator& h, const HostField& b, const HostField& x) {
  using Mem = typename Space::memory_space;
  DeviceField<Space> r("r", h.ny, h.nx);
  compute_residual<Space>(operator_to_device<Mem>(h), to_device<double, Mem>(b), to_device<double, Mem>(x), r);
  return to_host(r);
}

template <class Space>
HostField jacobi_on(const HostOperator& h, const HostField& b, const HostField& x, double weight) {
  using Mem = typename Space::memory_space;
  DeviceField<Space> y("y", h.ny, h.nx);
  jacobi_sweep<Space>(operator_to_device<Mem>(h), to_device<double, Mem>(b), to_device<double, Mem>(x), y, weight);
  return to_host(y);
}

template <class Space>
HostField gauss_seidel_on(const HostOperator& h, const HostField& b, const HostField& x, int sweeps) {
  using Mem = typename Space::memory_space;
  const auto op = operator_to_device<Mem>(h);
  const auto bd = to_device<double, Mem>(b);
  auto xd = to_device<double, Mem>(x);
  for (int s = 0; s < sweeps; ++s) gauss_seidel_sweep<Space>(op, bd, xd);
  return to_host(xd);
}

template <class Space>
double dot_on(const HostField& a, const HostField& b) {
  using Mem = typename Space::memory_space;
  return node_dot<Space>(to_device<double, Mem>(a), to_device<double, Mem>(b));
}

template <class Space>
HostField restrict_on(const HostField& fine) {
  using Mem = typename Space::memory_space;
  DeviceField<Space> coarse("coarse", CoarseAxis::for_fine(fine.ny).coarse_n, CoarseAxis::for_fine(fine.nx).coarse_n);
  restrict_full_weighting<Space>(to_device<double, Mem>(fine), coarse);
  return to_host(coarse);
}

template <class Space>
HostField prolongate_on(const HostField& coarse, int fine_nx, int fine_ny, const HostField& add_to = {}) {
  using Mem = typename Space::memory_space;
  DeviceField<Space> fine("fine", fine_ny, fine_nx);
  if (!add_to.values.empty()) Kokkos::deep_copy(fine, to_device<double, Mem>(add_to));
  prolongate_bilinear<Space>(to_device<double, Mem>(coarse), fine, !add_to.values.empty());
  return to_host(fine);
}

/// The operator-dependent transfer of a fine operator, as multigrid builds it.
template <class Space>
OperatorTransfer<typename Space::memory_space> transfer_of(const StencilOperator<typename Space::memory_space>& fine) {
  auto t = OperatorTransfer<typename Space::memory_space>::allocate(fine.nx, fine.ny, "transfer");
  compute_operator_transfer<Space>(fine, t);
  return t;
}

/// Prolongation (or, with `transpose`, restriction) by the operator-dependent transfer of `h`.
template <class Space>
HostField operator_transfer_on(const HostOperator& h, const HostField& v, bool transpose) {
  using Mem = typename Space::memory_space;
  const auto t = transfer_of<Space>(operator_to_device<Mem>(h));
  DeviceField<Space> out("out", transpose ? t.ay.coarse_n : h.ny, transpose ? t.ax.coarse_n : h.nx);
  if (transpose)
    restrict_transpose<Space>(t, to_device<double, Mem>(v), out);
  else
    prolongate<Space>(t, to_device<double, Mem>(v), out, false);
  return to_host(out);
}

/// The Galerkin coarse operator with the operator-dependent transfer, as multigrid builds it.
template <class Space>
HostOperator coarsen_on(const HostOperator& h) {
  using Mem = typename Space::memory_space;
  const auto fine = operator_to_device<Mem>(h);
  const auto t = transfer_of<Space>(fine);
  const auto coarse = StencilOperator<Mem>::allocate(t.ax.coarse_n, t.ay.coarse_n, true, !h.fixed.empty(), "c");
  coarsen_operator<Space>(fine, t, coarse);
  return operator_to_host(coarse);
}

}  // namespace grt::test
