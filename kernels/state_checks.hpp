#pragma once
// Health of the state after a step: non-finite values, grains outside the cell, speed and
// kinetic energy. Max and integer sums are exact in any order, so these are deterministic.

#include <Kokkos_Core.hpp>

#include "kernels/grains.hpp"
#include "kernels/kokkos_compat.hpp"
#include "kernels/reductions.hpp"

namespace grt {

struct GrainHealth {
  long non_finite = 0;  ///< grains with a NaN or Inf in position or velocity
  long outside = 0;     ///< grains whose centre is outside [0,W]×[0,H]
  double max_speed_mps = 0.0;
};

/// The largest |v_i| (m/s; 0 without grains).
template <class ExecSpace>
double max_speed_mps(const typename Grains<typename ExecSpace::memory_space>::Vector& v) {
  double max_speed2 = 0.0;
  Kokkos::parallel_reduce(
      "grt::max_grain_speed", Kokkos::RangePolicy<ExecSpace>(0, v.extent(0)),
      KOKKOS_LAMBDA(const int i, double& vmax) {
        const double s2 = double(v(i, 0)) * v(i, 0) + double(v(i, 1)) * v(i, 1);
        if (s2 > vmax) vmax = s2;
      },
      Kokkos::Max<double>(max_speed2));
  return v.extent(0) > 0 ? math::sqrt(max_speed2) : 0.0;
}

template <class ExecSpace>
GrainHealth check_grains(const Grains<typename ExecSpace::memory_space>& grains, double width_m, double height_m) {
  using Policy = Kokkos::RangePolicy<ExecSpace>;
  const auto x = grains.position_m;
  const auto v = grains.velocity_mps;
  const int n = int(grains.size());
  GrainHealth h;
  // Three passes, as Kokkos 3.4 has no reduction into several reducers at once.
  Kokkos::parallel_reduce(
      "grt::count_non_finite_grains", Policy(0, n),
      KOKKOS_LAMBDA(const int i, long& bad) {
        if (!(math::isfinite(double(x(i, 0))) && math::isfinite(double(x(i, 1))) && math::isfinite(double(v(i, 0))) &&
              math::isfinite(double(v(i, 1)))))
          ++bad;
      },
      h.non_finite);
  Kokkos::parallel_reduce(
      "grt::count_grains_outside", Policy(0, n),
      KOKKOS_LAMBDA(const int i, long& out) {
        // Written so that a NaN coordinate does not count as outside (it is counted above).
        if (!(x(i, 0) >= 0 && x(i, 0) <= width_m && x(i, 1) >= 0 && x(i, 1) <= height_m) &&
            math::isfinite(double(x(i, 0))) && math::isfinite(double(x(i, 1))))
          ++out;
      },
      h.outside);
  h.max_speed_mps = max_speed_mps<ExecSpace>(grains.velocity_mps);
  return h;
}

/// Σ_i ½ m_i |v_i|² (J), in a fixed order.
template <class ExecSpace>
double kinetic_energy_J(const Grains<typename ExecSpace::memory_space>& grains) {
  const auto v = grains.velocity_mps;
  const auto inv_mass = grains.inv_mass_per_kg;
  return deterministic_sum<ExecSpace>(
      "grt::kinetic_energy", grains.size(), KOKKOS_LAMBDA(const std::size_t i) {
        return 0.5 * (double(v(i, 0)) * v(i, 0) + double(v(i, 1)) * v(i, 1)) / double(inv_mass(i));
      });
}

/// Σ_i ½ I_i ω_i², I = m d²/8 (J), in a fixed order.
template <class ExecSpace>
double rotational_kinetic_energy_J(const Grains<typename ExecSpace::memory_space>& grains) {
  const auto w = grains.angular_velocity_radps;
  const auto d = grains.diameter_m;
  const auto inv_mass = grains.inv_mass_per_kg;
  return deterministic_sum<ExecSpace>(
      "grt::rotational_kinetic_energy", grains.size(), KOKKOS_LAMBDA(const std::size_t i) {
        return 0.0625 * double(d(i)) * d(i) * double(w(i)) * w(i) / double(inv_mass(i));
      });
}

/// Number of non-finite entries of a rank-2 node field.
template <class ExecSpace, class Field>
long count_non_finite(const Field& field) {
  long bad = 0;
  const int nx = int(field.extent(1));
  Kokkos::parallel_reduce(
      "grt::count_non_finite", Kokkos::RangePolicy<ExecSpace>(0, int(field.extent(0)) * nx),
      KOKKOS_LAMBDA(const int k, long& count) {
        if (!math::isfinite(double(field(k / nx, k % nx)))) ++count;
      },
      bad);
  return bad;
}

}  // namespace grt
