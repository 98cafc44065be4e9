#pragma once
// Host-side node fields for tests and benchmarks of the pressure code: a plain (ny, nx) array
// with copies to and from device Views, and random stencil operators.

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "kernels/stencil.hpp"

namespace grt::test {

/// A node field on the host, indexed (j, i) like the device fields.
struct HostField {
  int nx = 0, ny = 0;
  std::vector<double> values;

  HostField() = default;
  HostField(int nx_, int ny_, double value = 0.0) : nx(nx_), ny(ny_), values(std::size_t(nx_) * ny_, value) {}
  double& operator()(int j, int i) { return values[std::size_t(j) * nx + i]; }
  double operator()(int j, int i) const { return values[std::size_t(j) * nx + i]; }
};

/// A device View of element type T (double or Real) holding `host`.
template <class T, class Mem>
Kokkos::View<T**, Kokkos::LayoutRight, Mem> to_device(const HostField& host, const std::string& label = "field") {
  Kokkos::View<T**, Kokkos::LayoutRight, Mem> v(label, host.ny, host.nx);
  auto m = Kokkos::create_mirror_view(v);
  for (int j = 0; j < host.ny; ++j)
    for (int i = 0; i < host.nx; ++i) m(j, i) = T(host(j, i));
  Kokkos::deep_copy(v, m);
  return v;
}

template <class View>
HostField to_host(const View& v) {
  auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  HostField h(int(v.extent(1)), int(v.extent(0)));
  for (int j = 0; j < h.ny; ++j)
    for (int i = 0; i < h.nx; ++i) h(j, i) = double(m(j, i));
  return h;
}

inline HostField random_field(int nx, int ny, double lo, double hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  HostField f(nx, ny);
  for (auto& v : f.values) v = u(rng);
  return f;
}

/// The operator's arrays on the host (padded as in StencilOperator, walls zero); rising and
/// falling are empty for a five-point operator.
struct HostOperator {
  int nx = 0, ny = 0;
  HostField storage, face_x, face_y, rising, falling;
  std::vector<int> fixed;  // empty: no fixed nodes

  bool nine_point() const { return !rising.values.empty(); }
  bool is_fixed(int j, int i) const { return !fixed.empty() && fixed[std::size_t(j) * nx + i] != 0; }
};

/// Random storage in [0.1, 1] and conductances log-uniform over `decades` decades (large jumps
/// between neighbours), zero on the walls; with diagonal couplings if `nine_point`.
inline HostOperator random_operator(int nx, int ny, double decades, unsigned seed, bool nine_point = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  HostOperator op{nx, ny, HostField(nx, ny), HostField(nx + 1, ny), HostField(nx, ny + 1), {}, {}, {}};
  auto conductance = [&] { return std::pow(10.0, decades * u(rng)); };
  for (auto& s : op.storage.values) s = 0.1 + 0.9 * u(rng);
  for (int j = 0; j < ny; ++j)
    for (int i = 1; i < nx; ++i) op.face_x(j, i) = conductance();
  for (int j = 1; j < ny; ++j)
    for (int i = 0; i < nx; ++i) op.face_y(j, i) = conductance();
  if (nine_point) {
    op.rising = op.falling = HostField(nx + 1, ny + 1);
    for (int j = 1; j < ny; ++j)
      for (int i = 1; i < nx; ++i) op.rising(j, i) = 0.3 * conductance(), op.falling(j, i) = 0.3 * conductance();
  }
  return op;
}

template <class Mem>
StencilOperator<Mem> operator_to_device(const HostOperator& h) {
  auto op = StencilOperator<Mem>::allocate(h.nx, h.ny, h.nine_point(), !h.fixed.empty(), "test_operator");
  Kokkos::deep_copy(op.storage, to_device<double, Mem>(h.storage));
  Kokkos::deep_copy(op.face_x, to_device<double, Mem>(h.face_x));
  Kokkos::deep_copy(op.face_y, to_device<double, Mem>(h.face_y));
  if (h.nine_point()) {
    Kokkos::deep_copy(op.rising, to_device<double, Mem>(h.rising));
    Kokkos::deep_copy(op.falling, to_device<double, Mem>(h.falling));
  }
  if (!h.fixed.empty()) {
    auto m = Kokkos::create_mirror_view(op.fixed);
    for (int j = 0; j < h.ny; ++j)
      for (int i = 0; i < h.nx; ++i) m(j, i) = std::uint8_t(h.fixed[std::size_t(j) * h.nx + i]);
    Kokkos::deep_copy(op.fixed, m);
  }
  return op;
}

template <class Mem>
HostOperator operator_to_host(const StencilOperator<Mem>& op) {
  HostOperator h{op.nx, op.ny, to_host(op.storage), to_host(op.face_x), to_host(op.face_y), {}, {}, {}};
  if (op.nine_point()) h.rising = to_host(op.rising), h.falling = to_host(op.falling);
  if (op.has_fixed_nodes()) {
    const auto f = to_host(op.fixed);
    for (const double v : f.values) h.fixed.push_back(int(v));
  }
  return h;
}

/// Largest |a − b| over the nodes.
inline double max_difference(const HostField& a, const HostField& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.values.size(); ++k) d = std::max(d, std::abs(a.values[k] - b.values[k]));
  return d;
}

inline double max_abs(const HostField& a) {
  double m = 0.0;
  for (const double v : a.values) m = std::max(m, std::abs(v));
  return m;
}

}  // namespace grt::test
