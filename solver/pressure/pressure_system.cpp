#include "solver/pressure/pressure_system.hpp"

#include <cmath>
#include <sstream>

#include "kernels/execution_spaces.hpp"
#include "kernels/reductions.hpp"

namespace grt {

namespace {

bool positive_finite(double v) {
  return std::isfinite(v) && v > 0.0;
}

std::string describe(const char* name, double value, const char* requirement) {
  std::ostringstream s;
  s << name << " must be " << requirement << ", got " << value;
  return s.str();
}

}  // namespace

std::string GasParameters::validate() const {
  if (!positive_finite(viscosity_Pa_s)) return describe("gas viscosity_Pa_s", viscosity_Pa_s, "positive");
  if (!positive_finite(ambient_pressure_Pa))
    return describe("gas ambient_pressure_Pa", ambient_pressure_Pa, "positive");
  if (!positive_finite(grain_diameter_m)) return describe("gas grain_diameter_m", grain_diameter_m, "positive");
  if (!positive_finite(carman_kozeny_constant))
    return describe("gas carman_kozeny_constant", carman_kozeny_constant, "positive");
  if (!(permeability_cutoff_solid_fraction > 0.0 && permeability_cutoff_solid_fraction < 1.0))
    return describe("gas permeability_cutoff_solid_fraction", permeability_cutoff_solid_fraction, "in (0, 1)");
  return {};
}

namespace pressure_detail {

KOKKOS_INLINE_FUNCTION double harmonic_mean(double a, double b) {
  const double sum = a + b;
  return sum > 0.0 ? 2.0 * a * b / sum : 0.0;
}

/// Length of the control-volume face crossing the row (or column) `index` of `count`
/// nodes: the spacing, halved on a wall.
KOKKOS_INLINE_FUNCTION double face_length(int index, int count, double spacing) {
  return (index == 0 || index == count - 1) ? 0.5 * spacing : spacing;
}

/// Conductances T_f: harmonic mean of K = P⁻ κ(ρ⁻)/μ of the two nodes, times length/distance.
template <class ExecSpace, class Mem>
void assemble_faces(const NodeGrid& grid, const GasStepFields<Mem>& fields, const GasParameters& gas,
                    const StencilOperator<Mem>& op) {
  const auto rho = fields.solid_fraction_before;
  const auto p = fields.overpressure_before_Pa;
  const double p0 = gas.ambient_pressure_Pa, mu = gas.viscosity_Pa_s;
  const int nx = grid.nx, ny = grid.ny;
  const double dx = grid.dx_m, dy = grid.dy_m;
  auto conductivity = KOKKOS_LAMBDA(int j, int i) {
    return (p0 + p(j, i)) * carman_kozeny_permeability_m2(double(rho(j, i)), gas) / mu;
  };
  for_each_node<ExecSpace>(
      "grt::assemble_pressure::faces", ny + 1, nx + 1, KOKKOS_LAMBDA(const int j, const int i) {
        if (j < ny) {
          const bool inner = i > 0 && i < nx;
          op.face_x(j, i) =
              inner ? harmonic_mean(conductivity(j, i - 1), conductivity(j, i)) * face_length(j, ny, dy) / dx : 0.0;
        }
        if (i < nx) {
          const bool inner = j > 0 && j < ny;
          op.face_y(j, i) =
              inner ? harmonic_mean(conductivity(j - 1, i), conductivity(j, i)) * face_length(i, nx, dx) / dy : 0.0;
        }
      });
}

/// Storage φ⁺A/Δt, the fixed-node mask, and the right-hand side with the advective fluxes.
template <class ExecSpace, class Mem>
void assemble_rows(const NodeGrid& grid, const GasStepFields<Mem>& fields, const GasParameters& gas, double dt_s,
                   const OpenWalls& open, const PressureSystem<Mem>& system) {
  const auto rho_old = fields.solid_fraction_before, rho_new = fields.solid_fraction_after;
  const auto ux = fields.grain_velocity_x_m_s, uy = fields.grain_velocity_y_m_s;
  const auto p = fields.overpressure_before_Pa;
  const auto op = system.op;
  const auto rhs = system.rhs;
  const double p0 = gas.ambient_pressure_Pa;
  const int nx = grid.nx, ny = grid.ny;
  const bool with_fixed = open.any();
  const OpenWalls walls = open;
  // Gas flux density carried by the grains, φ⁻ P⁻ u (Pa·m/s), at a node.
  auto carried_x = KOKKOS_LAMBDA(int j, int i) {
    return (1.0 - rho_old(j, i)) * (p0 + p(j, i)) * ux(j, i);
  };
  auto carried_y = KOKKOS_LAMBDA(int j, int i) {
    return (1.0 - rho_old(j, i)) * (p0 + p(j, i)) * uy(j, i);
  };
  for_each_node<ExecSpace>(
      "grt::assemble_pressure::rows", ny, nx, KOKKOS_LAMBDA(const int j, const int i) {
        const double area_over_dt = grid.control_area_m2(i, j) / dt_s;
        const double phi_old = 1.0 - double(rho_old(j, i)), phi_new = 1.0 - double(rho_new(j, i));
        op.storage(j, i) = phi_new * area_over_dt;
        const double ly = face_length(j, ny, grid.dy_m), lx = face_length(i, nx, grid.dx_m);
        const double qx = carried_x(j, i), qy = carried_y(j, i);
        double outflow = 0.0;  // Σ_f F_f, mean of the two nodes' flux densities on each face
        if (i + 1 < nx) outflow += 0.5 * (qx + carried_x(j, i + 1)) * ly;
        if (i > 0) outflow -= 0.5 * (carried_x(j, i - 1) + qx) * ly;
        if (j + 1 < ny) outflow += 0.5 * (qy + carried_y(j + 1, i)) * lx;
        if (j > 0) outflow -= 0.5 * (carried_y(j - 1, i) + qy) * lx;
        const bool fixed = with_fixed && ((walls.left && i == 0) || (walls.right && i == nx - 1) ||
                                          (walls.bottom && j == 0) || (walls.top && j == ny - 1));
        if (with_fixed) op.fixed(j, i) = fixed ? 1 : 0;
        const double released = (double(rho_new(j, i)) - double(rho_old(j, i))) * p0;  // (φ⁻ − φ⁺) P₀
        rhs(j, i) = fixed ? 0.0 : area_over_dt * (phi_old * p(j, i) + released) - outflow;
      });
}

}  // namespace pressure_detail

template <class ExecSpace>
void assemble_pressure_system(const NodeGrid& grid, const GasStepFields<typename ExecSpace::memory_space>& fields,
                              const GasParameters& gas, double dt_s, const OpenWalls& open,
                              PressureSystem<typename ExecSpace::memory_space>& system) {
  using Mem = typename ExecSpace::memory_space;
  if (system.op.nx != grid.nx || system.op.ny != grid.ny || system.op.has_fixed_nodes() != open.any()) {
    system.op = StencilOperator<Mem>::allocate(grid.nx, grid.ny, false, open.any(), "pressure_operator");
    system.rhs = NodeFieldDouble<Mem>("pressure_rhs", grid.ny, grid.nx);
  }
  pressure_detail::assemble_faces<ExecSpace>(grid, fields, gas, system.op);
  pressure_detail::assemble_rows<ExecSpace>(grid, fields, gas, dt_s, open, system);
}

namespace pressure_detail {

/// Number of nodes (j, i) of `field`'s shape where ok(j, i) fails (an integer sum: deterministic).
template <class ExecSpace, class Field, class Ok>
long count_bad_nodes(const Field& field, Ok ok) {
  long bad = 0;
  Kokkos::parallel_reduce(
      "grt::check_gas_step", node_policy<ExecSpace>(int(field.extent(0)), int(field.extent(1))),
      KOKKOS_LAMBDA(const int j, const int i, long& sum) { sum += ok(j, i) ? 0 : 1; }, bad);
  return bad;
}

/// Number of nodes where a field's value fails `ok`.
template <class ExecSpace, class Field, class Ok>
long count_bad(const Field& field, Ok ok) {
  return count_bad_nodes<ExecSpace>(
      field, KOKKOS_LAMBDA(const int j, const int i) { return ok(double(field(j, i))); });
}

struct IsSolidFraction {
  KOKKOS_INLINE_FUNCTION bool operator()(double v) const { return v >= 0.0 && v < 1.0; }  // false for NaN
};
struct IsFinite {
  KOKKOS_INLINE_FUNCTION bool operator()(double v) const { return v - v == 0.0; }  // inf − inf and NaN are NaN
};

}  // namespace pressure_detail

template <class ExecSpace>
std::string check_gas_step(const GasStepFields<typename ExecSpace::memory_space>& fields, const GasParameters& gas,
                           double dt_s) {
  using pressure_detail::count_bad;
  if (auto problem = gas.validate(); !problem.empty()) return problem;
  if (!positive_finite(dt_s)) return describe("gas step dt_s", dt_s, "positive");
  const auto& p = fields.overpressure_before_Pa;
  for (const auto* f : {&fields.solid_fraction_before, &fields.solid_fraction_after, &fields.grain_velocity_x_m_s,
                        &fields.grain_velocity_y_m_s})
    if (f->extent(0) != p.extent(0) || f->extent(1) != p.extent(1)) return "gas step fields differ in size";
  const pressure_detail::IsSolidFraction solid_fraction;
  const pressure_detail::IsFinite finite;
  // One pass for the usual case that all is well; the per-field counts only to word a problem.
  const auto sf_before = fields.solid_fraction_before, sf_after = fields.solid_fraction_after;
  const auto vx = fields.grain_velocity_x_m_s, vy = fields.grain_velocity_y_m_s;
  const auto all_fine = KOKKOS_LAMBDA(const int j, const int i) {
    return solid_fraction(double(sf_before(j, i))) && solid_fraction(double(sf_after(j, i))) &&
           finite(double(vx(j, i))) && finite(double(vy(j, i))) && finite(double(p(j, i)));
  };
  if (pressure_detail::count_bad_nodes<ExecSpace>(p, all_fine) == 0) return {};
  std::ostringstream s;
  if (const long n = count_bad<ExecSpace>(fields.solid_fraction_before, solid_fraction))
    s << n << " nodes with solid fraction before the step outside [0, 1)";
  else if (const long m = count_bad<ExecSpace>(fields.solid_fraction_after, solid_fraction))
    s << m << " nodes with solid fraction after the step outside [0, 1)";
  else if (const long k = count_bad<ExecSpace>(fields.grain_velocity_x_m_s, finite) +
                          count_bad<ExecSpace>(fields.grain_velocity_y_m_s, finite))
    s << k << " non-finite grain velocity entries";
  else if (const long q = count_bad<ExecSpace>(p, finite))
    s << q << " non-finite overpressure entries";
  return s.str();
}

template <class ExecSpace>
double gas_content(const NodeGrid& grid, const NodeField<typename ExecSpace::memory_space>& solid_fraction,
                   const NodeFieldDouble<typename ExecSpace::memory_space>& overpressure_Pa,
                   double ambient_pressure_Pa) {
  const std::size_t nx = std::size_t(grid.nx);
  return deterministic_sum<ExecSpace>(
      "grt::gas_content", std::size_t(grid.node_count()), KOKKOS_LAMBDA(const std::size_t k) {
        const int j = int(k / nx), i = int(k % nx);
        return (1.0 - double(solid_fraction(j, i))) * (ambient_pressure_Pa + overpressure_Pa(j, i)) *
               grid.control_area_m2(i, j);
      });
}

#define GRT_INSTANTIATE(Space)                                                                                         \
  template void assemble_pressure_system<Space>(const NodeGrid&, const GasStepFields<Space::memory_space>&,            \
                                                const GasParameters&, double, const OpenWalls&,                        \
                                                PressureSystem<Space::memory_space>&);                                 \
  template std::string check_gas_step<Space>(const GasStepFields<Space::memory_space>&, const GasParameters&, double); \
  template double gas_content<Space>(const NodeGrid&, const NodeField<Space::memory_space>&,                           \
                                     const NodeFieldDouble<Space::memory_space>&, double);
GRT_FOR_EACH_EXECUTION_SPACE(GRT_INSTANTIATE)
#undef GRT_INSTANTIATE

}  // namespace grt
