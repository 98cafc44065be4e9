#pragma once
// Shared by the contact tests: grains from host arrays onto a backend, binning plus detection
// in one call, and host copies of the contact record.

#include <Kokkos_Core.hpp>

#include <cstdint>
#include <random>
#include <vector>

#include "kernels/cell_binning.hpp"
#include "kernels/contact_detection.hpp"
#include "kernels/grains.hpp"

namespace grt::test {

inline constexpr double grain_density_kg_m3 = 1050.0;

/// The value as grain data holds it: the references compute from exactly what the kernels see.
inline double as_real(double value) {
  return double(grt::Real(value));
}

/// Grains as host arrays; mass from the diameter as a sphere of grain_density_kg_m3.
struct HostGrains {
  std::vector<double> x, y, d, vx, vy;
  void add(double x_m, double y_m, double d_m, double vx_mps = 0.0, double vy_mps = 0.0) {
    x.push_back(as_real(x_m)), y.push_back(as_real(y_m)), d.push_back(as_real(d_m));
    vx.push_back(as_real(vx_mps)), vy.push_back(as_real(vy_mps));
  }
  int size() const { return int(x.size()); }
  static double inv_mass_per_kg(double d_m) {
    return as_real(1.0 / (grain_density_kg_m3 * grt::pi * d_m * d_m * d_m / 6.0));
  }
  static double mass_kg(double d_m) { return 1.0 / inv_mass_per_kg(d_m); }
  double largest_diameter() const {
    double m = 0.0;
    for (double di : d) m = di > m ? di : m;
    return m;
  }
};

/// n grains uniformly in a width × height box (overlaps allowed), diameters d0·[0.8, 1.2], and
/// velocity components uniform in [−max_speed, max_speed].
inline HostGrains random_grains(int n, double width_m, double height_m, double d0_m, unsigned seed,
                                double max_speed_mps = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, width_m), uy(0.0, height_m), ud(0.8 * d0_m, 1.2 * d0_m),
      uv(-max_speed_mps, max_speed_mps);
  HostGrains g;
  for (int i = 0; i < n; ++i) g.add(ux(rng), uy(rng), ud(rng), uv(rng), uv(rng));
  return g;
}

template <class Space>
grt::Grains<typename Space::memory_space> to_device(const HostGrains& h) {
  grt::Grains<typename Space::memory_space> g(h.x.size());
  auto pos = Kokkos::create_mirror_view(g.position_m);
  auto vel = Kokkos::create_mirror_view(g.velocity_mps);
  auto dia = Kokkos::create_mirror_view(g.diameter_m);
  auto vol = Kokkos::create_mirror_view(g.volume_m3);
  auto inv = Kokkos::create_mirror_view(g.inv_mass_per_kg);
  for (int i = 0; i < h.size(); ++i) {
    pos(i, 0) = grt::Real(h.x[i]), pos(i, 1) = grt::Real(h.y[i]);
    vel(i, 0) = grt::Real(h.vx[i]), vel(i, 1) = grt::Real(h.vy[i]);
    dia(i) = grt::Real(h.d[i]);
    vol(i) = grt::Real(grt::pi * h.d[i] * h.d[i] * h.d[i] / 6.0);
    inv(i) = grt::Real(HostGrains::inv_mass_per_kg(h.d[i]));
  }
  Kokkos::deep_copy(g.position_m, pos);
  Kokkos::deep_copy(g.velocity_mps, vel);
  Kokkos::deep_copy(g.diameter_m, dia);
  Kokkos::deep_copy(g.volume_m3, vol);
  Kokkos::deep_copy(g.inv_mass_per_kg, inv);
  return g;
}

/// Grains on a backend with their bins and contacts.
template <class Space>
struct Detected {
  using Mem = typename Space::memory_space;
  grt::Grains<Mem> grains;
  grt::CellBins<Mem> bins;
  grt::Contacts<Mem> contacts;
};

/// Bins with the smallest allowed cells (largest diameter + alert distance) and detects.
template <class Space>
Detected<Space> detect(const HostGrains& h, const grt::DetectionSettings& s) {
  Detected<Space> r;
  r.grains = to_device<Space>(h);
  const auto grid = grt::CellGrid::for_box(s.width_m, s.height_m, h.largest_diameter() + s.alert_distance_m);
  grt::bin_grains<Space>(r.grains.position_m, grid, r.bins);
  grt::detect_contacts<Space>(r.grains, r.bins, s, r.contacts);
  return r;
}

template <class View>
auto to_host_vector(const View& v, int n) {
  auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  return std::vector<typename View::non_const_value_type>(m.data(), m.data() + n);
}

/// The contact record on the host, entries [0, count) only.
struct HostContacts {
  std::vector<int> first, second, owned_offset, incident_offset, incident;
  std::vector<std::int64_t> key;
  std::vector<double> normal_x, normal_y, gap_m, inv_mass_sum;
};

template <class Mem>
HostContacts to_host(const grt::Contacts<Mem>& c) {
  HostContacts h;
  h.first = to_host_vector(c.first, c.count);
  h.second = to_host_vector(c.second, c.count);
  h.key = to_host_vector(c.key, c.count);
  h.owned_offset = to_host_vector(c.owned_offset, int(c.owned_offset.extent(0)));
  h.incident_offset = to_host_vector(c.incident_offset, int(c.incident_offset.extent(0)));
  h.incident = to_host_vector(c.incident, c.incident_count);
  const auto normal = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), c.normal);
  const auto gap = to_host_vector(c.gap_m, c.count);
  const auto w = to_host_vector(c.inv_mass_sum_per_kg, c.count);
  for (int k = 0; k < c.count; ++k) {
    h.normal_x.push_back(normal(k, 0)), h.normal_y.push_back(normal(k, 1));
    h.gap_m.push_back(gap[k]), h.inv_mass_sum.push_back(w[k]);
  }
  return h;
}

}  // namespace grt::test
