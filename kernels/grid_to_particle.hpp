#pragma once
// Grid → particle interpolation (DESIGN.md §1, paper eq. 2): the gas force on grain i is
// F_i = −V_i ∇P(x_i) / ρ(x_i), so its acceleration is a_i = −∇P(x_i) / (ρ_s ρ(x_i)), with ∇P and
// ρ interpolated to the grain by the same bilinear weights that smoothed the grains onto the
// nodes (bilinear_weights in particle_to_grid.hpp). One material: ρ_s is a scalar.
//
// Each grain only reads its four nodes and writes its own entry: no atomics, deterministic.

#include <Kokkos_Core.hpp>

#include "kernels/grains.hpp"
#include "kernels/kokkos_compat.hpp"
#include "kernels/node_grid.hpp"
#include "kernels/particle_to_grid.hpp"
#include "kernels/types/precision.hpp"

namespace grt {

/// ∇P on the nodes (Pa/m), indexed (j, i) like every NodeField.
template <class MemorySpace>
struct PressureGradient {
  NodeField<MemorySpace> x_pa_per_m;
  NodeField<MemorySpace> y_pa_per_m;

  PressureGradient() = default;
  explicit PressureGradient(const NodeGrid& grid)
      : x_pa_per_m("pressure_gradient_x", grid.ny, grid.nx), y_pa_per_m("pressure_gradient_y", grid.ny, grid.nx) {}
};

/// Derivative along one grid line from the values before, at and after a node (index k of n):
/// central inside, one-sided on the walls (k = 0 or n-1), so a linear field is differentiated
/// exactly everywhere. Needs n ≥ 2, which every NodeGrid has.
KOKKOS_INLINE_FUNCTION double node_derivative(double before, double at, double after, int k, int n, double h) {
  if (k == 0) return (after - at) / h;
  if (k == n - 1) return (at - before) / h;
  return (after - before) / (2.0 * h);
}

/// ∇P at every node of `grid` from the node pressure (Pa, double: differences of P are taken
/// before rounding to Real, as overpressures are ~0.3 % of P).
template <class ExecSpace>
void pressure_gradient_at_nodes(const NodeGrid& grid,
                                const NodeFieldDouble<typename ExecSpace::memory_space>& pressure_pa,
                                const PressureGradient<typename ExecSpace::memory_space>& gradient) {
  const auto gx = gradient.x_pa_per_m;
  const auto gy = gradient.y_pa_per_m;
  const int nx = grid.nx, ny = grid.ny;
  Kokkos::parallel_for(
      "grt::pressure_gradient_at_nodes", Kokkos::RangePolicy<ExecSpace>(0, int(grid.node_count())),
      KOKKOS_LAMBDA(const int node) {
        const int j = node / nx, i = node - j * nx;
        const int left = max_of(i - 1, 0), right = min_of(i + 1, nx - 1);
        const int below = max_of(j - 1, 0), above = min_of(j + 1, ny - 1);
        const double p = pressure_pa(j, i);
        gx(j, i) = Real(node_derivative(pressure_pa(j, left), p, pressure_pa(j, right), i, nx, grid.dx_m));
        gy(j, i) = Real(node_derivative(pressure_pa(below, i), p, pressure_pa(above, i), j, ny, grid.dy_m));
      });
}

/// The node field `field` at the point whose weights are `w`: Σ over the cell's corners of
/// w · field.
template <class Field>
KOKKOS_INLINE_FUNCTION double interpolate_at(const Field& field, const BilinearWeights& w) {
  double value = 0.0;
  for (int b = 0; b < 2; ++b)
    for (int a = 0; a < 2; ++a) value += w.weight(a, b) * field(w.row + b, w.column + a);
  return value;
}

/// Gas acceleration of every grain, a_i = −∇P(x_i) / (ρ_s · max(ρ(x_i), solid_fraction_floor)), into
/// `acceleration_mps2` (N × 2).
///
/// `solid_fraction` is ρ on the nodes (from smooth_grains_to_nodes), `solid_density_kgpm3` is ρ_s.
/// The floor guards the division only: when ρ was smoothed from these same grains it is never
/// reached for a floor below the grain's own share. With the monolayer conversion grain i alone
/// gives its nodes ρ_n ≥ w_in V_i / (A_n d̄), hence ρ(x_i) ≥ Σ_n w_in² V_i / (A_n d̄) ≥
/// V_i / (4 dx dy d̄) (Σ w² ≥ 1/4 for four weights summing to 1, A_n ≤ dx dy): about 0.02 for
/// d_i = d̄ and Δ = 2.5 d̄ (with the area conversion π d_i² / (16 dx dy), 0.03). The floor matters
/// for grains on a ρ that did not come from them (an empty node region, a field from another
/// step), where it caps the acceleration instead of dividing by ~0.
template <class ExecSpace>
void gas_acceleration(const NodeGrid& grid, const typename Grains<typename ExecSpace::memory_space>::Vector& position_m,
                      const PressureGradient<typename ExecSpace::memory_space>& gradient,
                      const NodeField<typename ExecSpace::memory_space>& solid_fraction, double solid_density_kgpm3,
                      double solid_fraction_floor,
                      const typename Grains<typename ExecSpace::memory_space>::Vector& acceleration_mps2) {
  const CellGrid cells = cells_between_nodes(grid);
  const auto gx = gradient.x_pa_per_m;
  const auto gy = gradient.y_pa_per_m;
  Kokkos::parallel_for(
      "grt::gas_acceleration", Kokkos::RangePolicy<ExecSpace>(0, int(position_m.extent(0))),
      KOKKOS_LAMBDA(const int g) {
        const BilinearWeights w = bilinear_weights(cells, position_m(g, 0), position_m(g, 1));
        const double rho = max_of(interpolate_at(solid_fraction, w), solid_fraction_floor);
        const double scale = -1.0 / (solid_density_kgpm3 * rho);
        acceleration_mps2(g, 0) = Real(scale * interpolate_at(gx, w));
        acceleration_mps2(g, 1) = Real(scale * interpolate_at(gy, w));
      });
}

}  // namespace grt
