#pragma once
// The explicit parts of the Moreau–Jean step (DESIGN.md §1): the free velocity before the
// contact solve, and the position update after it. Per grain, no reductions: deterministic.

#include <Kokkos_Core.hpp>

#include "kernels/grains.hpp"

namespace grt {

/// v* = v + Δt (g + a_gas). `gas_acceleration_mps2` may be an empty View (gas off): then
/// v* = v + Δt g.
template <class ExecSpace>
void free_velocity(const typename Grains<typename ExecSpace::memory_space>::Vector& velocity_mps,
                   const typename Grains<typename ExecSpace::memory_space>::Vector& gas_acceleration_mps2,
                   double gravity_x_mps2, double gravity_y_mps2, double dt_s,
                   const typename Grains<typename ExecSpace::memory_space>::Vector& free_velocity_mps) {
  const bool with_gas = gas_acceleration_mps2.extent(0) == velocity_mps.extent(0) && velocity_mps.extent(0) > 0;
  Kokkos::parallel_for(
      "grt::free_velocity", Kokkos::RangePolicy<ExecSpace>(0, velocity_mps.extent(0)), KOKKOS_LAMBDA(const int i) {
        double ax = gravity_x_mps2, ay = gravity_y_mps2;
        if (with_gas) ax += gas_acceleration_mps2(i, 0), ay += gas_acceleration_mps2(i, 1);
        free_velocity_mps(i, 0) = Real(velocity_mps(i, 0) + dt_s * ax);
        free_velocity_mps(i, 1) = Real(velocity_mps(i, 1) + dt_s * ay);
      });
}

/// x ← x + Δt v.
template <class ExecSpace>
void advance_positions(const typename Grains<typename ExecSpace::memory_space>::Vector& position_m,
                       const typename Grains<typename ExecSpace::memory_space>::Vector& velocity_mps, double dt_s) {
  Kokkos::parallel_for(
      "grt::advance_positions", Kokkos::RangePolicy<ExecSpace>(0, position_m.extent(0)), KOKKOS_LAMBDA(const int i) {
        position_m(i, 0) = Real(position_m(i, 0) + dt_s * velocity_mps(i, 0));
        position_m(i, 1) = Real(position_m(i, 1) + dt_s * velocity_mps(i, 1));
      });
}

}  // namespace grt
