#pragma once
// The per-step linear system of the gas pressure (DESIGN.md §1), discretised in conservative
// form with finite volumes around the nodes:
//
//   ∂(φP)/∂t + ∇·(φ P u) = ∇·(K ∇P),   K = P κ(ρ)/μ,   φ = 1 − ρ
//
// Integrated over node n's control volume A_n from t to t + Δt, unknown p' = P − P₀:
//
//   φ⁺_n A_n/Δt · p'⁺_n + Σ_f T_f (p'⁺_n − p'⁺_nb) =
//       A_n/Δt · (φ⁻_n p'⁻_n + (φ⁻_n − φ⁺_n) P₀) − Σ_f F_f
//
// with ⁻ the level before the grain move and ⁺ after it:
// - T_f = K_f · (face length)/(node distance), K from the OLD pressure and the old solid
//   fraction (semi-implicit: coefficient old, gradient new, so the system is linear, symmetric
//   and positive definite); K_f is the HARMONIC mean of the two nodes' K. Harmonic, because the
//   flux between two nodes passes through one half-cell of each in series: next to a packing
//   (κ up to ~10³ below a bubble's) the arithmetic mean would let gas through the packing's edge
//   as if the half-cell were open. For smooth K both are second order.
// - F_f is the explicit advective flux of gas carried by the grains out through face f: the
//   mean of the two nodes' (φ⁻ P⁻ u·n) times the face length. It is antisymmetric (what leaves
//   one node enters its neighbour) and zero through walls.
// Summed over a closed cell, every T_f and F_f term cancels in pairs, so
// Σ_n φ⁺ P⁺ A_n = Σ_n φ⁻ P⁻ A_n exactly, up to the solver's residual: the gas is conserved.
// (φ⁻ − φ⁺) P₀ is formed as one product, not as a difference of two ~P₀ terms, to keep the
// ~0.3 % overpressure accurate.
//
// Open walls: the nodes on a chosen wall are fixed at P = P₀ (p' = 0) by Dirichlet rows (the
// `fixed` mask of kernels/stencil.hpp, right-hand side 0); gas then leaves or enters through
// them, and the total is no longer conserved.

#include <Kokkos_Core.hpp>

#include <string>

#include "kernels/kokkos_compat.hpp"
#include "kernels/node_grid.hpp"
#include "kernels/stencil.hpp"

namespace grt {

/// Physical parameters of the gas (SI units; DESIGN.md §1–2).
struct GasParameters {
  double viscosity_Pa_s = 1.8e-5;
  double ambient_pressure_Pa = 101325.0;             ///< P₀
  double grain_diameter_m = 140e-6;                  ///< d in Carman–Kozeny
  double carman_kozeny_constant = 180.0;             ///< C (Ergun: 150)
  double permeability_cutoff_solid_fraction = 0.25;  ///< ρ_c: κ is evaluated at max(ρ, ρ_c)

  /// An empty string when the parameters are usable, else what is wrong, naming the field.
  std::string validate() const;
};

/// Carman–Kozeny permeability κ = d² φ³ / (C (1 − φ)²) at max(ρ, ρ_c), φ = 1 − that (m²).
KOKKOS_INLINE_FUNCTION double carman_kozeny_permeability_m2(double solid_fraction, const GasParameters& gas) {
  const double rho = max_of(solid_fraction, gas.permeability_cutoff_solid_fraction);
  const double phi = 1.0 - rho;
  return gas.grain_diameter_m * gas.grain_diameter_m * phi * phi * phi / (gas.carman_kozeny_constant * rho * rho);
}

/// Walls held at P₀ ("open"); all false is the closed cell.
struct OpenWalls {
  bool left = false;    ///< x = 0
  bool right = false;   ///< x = W
  bool bottom = false;  ///< y = 0
  bool top = false;     ///< y = H
  bool any() const { return left || right || bottom || top; }
};

/// The node fields one gas step reads. Solid fractions must lie in [0, 1).
template <class MemorySpace>
struct GasStepFields {
  NodeField<MemorySpace> solid_fraction_before;  ///< ρ⁻, before the grains move
  NodeField<MemorySpace> solid_fraction_after;   ///< ρ⁺, after
  NodeField<MemorySpace> grain_velocity_x_m_s;   ///< grain velocity field u over the step
  NodeField<MemorySpace> grain_velocity_y_m_s;
  NodeFieldDouble<MemorySpace> overpressure_before_Pa;  ///< p'⁻ = P⁻ − P₀
};

/// A x = b for the new overpressure p'⁺ (integrated rows, see kernels/stencil.hpp).
template <class MemorySpace>
struct PressureSystem {
  StencilOperator<MemorySpace> op;
  NodeFieldDouble<MemorySpace> rhs;
};

/// Fills `system` (allocating it when its size or open-wall layout differs) for one step of
/// length dt_s. Preconditions (checked by check_gas_step): valid parameters, dt_s > 0, solid
/// fractions in [0, 1).
template <class ExecSpace>
void assemble_pressure_system(const NodeGrid& grid, const GasStepFields<typename ExecSpace::memory_space>& fields,
                              const GasParameters& gas, double dt_s, const OpenWalls& open,
                              PressureSystem<typename ExecSpace::memory_space>& system);

/// An empty string when a step with these inputs is well posed, else what is wrong.
template <class ExecSpace>
std::string check_gas_step(const GasStepFields<typename ExecSpace::memory_space>& fields, const GasParameters& gas,
                           double dt_s);

/// Total gas content Σ_n (1 − ρ_n)(P₀ + p'_n) A_n (Pa·m²), in a fixed summation order.
template <class ExecSpace>
double gas_content(const NodeGrid& grid, const NodeField<typename ExecSpace::memory_space>& solid_fraction,
                   const NodeFieldDouble<typename ExecSpace::memory_space>& overpressure_Pa,
                   double ambient_pressure_Pa);

}  // namespace grt
