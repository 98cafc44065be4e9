#pragma once
// Stencil kernels of the gas pressure operator on the node grid (DESIGN.md §1):
//
//   (A p)_n = storage_n · p_n + Σ_{couplings c of n} conductance_c · (p_n − p_nb(c))
//
// Scaling: every row is INTEGRATED over node n's control volume (finite volumes around
// nodes), so for the gas equation storage_n = φ_n·A_n/Δt (m²/s) and a face conductance is
// K_f·(face length)/(node distance) (m²/s), and b is the integrated right-hand side. In this
// form A is symmetric on any grid (walls and non-uniform coarse levels included); dividing by
// A_n ("per area") would not be. A residual is then a control-volume integral too, which is
// why restriction is the plain transpose of prolongation (kernels/stencil_transfer.hpp).
//
// Couplings: the five-point operator of the gas equation has the four faces. Multigrid's
// Galerkin coarse levels also couple diagonal neighbours (nine points); those operators carry
// two more arrays and are smoothed with four colours instead of two.
//
// Storage layout, with one padding entry on each side so that walls need no branches:
//   face_x(j, i), i = 0..nx:  between (j, i−1) and (j, i);
//   face_y(j, i), j = 0..ny:  between (j−1, i) and (j, i);
//   rising(j, i), falling(j, i), j = 0..ny, i = 0..nx: the diagonals of the cell whose upper
//     right corner is (j, i): rising joins (j−1, i−1)–(j, i), falling joins (j−1, i)–(j, i−1).
// Entries on or beyond a wall are zero (zero normal flux); kernels read the neighbour across a
// wall at a clamped index, where the zero coefficient cancels it.
//
// Dirichlet ("open" wall) nodes: an optional `fixed` mask. The row of a fixed node is
// storage_n · p_n = b_n with b_n = 0, so every kernel keeps p = 0 there exactly; the couplings
// of its free neighbours to it stay in the arrays and multiply that zero. On vectors that
// vanish at the fixed nodes (all that the solvers produce) this is the symmetric operator with
// the boundary value eliminated, and the conductances to the wall remain visible to the
// multigrid transfer and the Galerkin product.
//
// Everything is a per-node gather with one writer per entry, and sums go through
// grt::deterministic_sum: results are bit-identical for any thread count.

#include <Kokkos_Core.hpp>

#include <cstdint>
#include <string>
#include <type_traits>

#include "kernels/kokkos_compat.hpp"
#include "kernels/node_grid.hpp"
#include "kernels/reductions.hpp"

namespace grt {

template <class MemorySpace>
using NodeMask = Kokkos::View<std::uint8_t**, Kokkos::LayoutRight, MemorySpace>;

/// Policy over all nodes (j, i), the last index fastest (contiguous rows; coalesced on GPUs).
template <class ExecSpace>
using NodePolicy = Kokkos::MDRangePolicy<ExecSpace, Kokkos::Rank<2, Kokkos::Iterate::Right, Kokkos::Iterate::Right>>;

template <class ExecSpace>
NodePolicy<ExecSpace> node_policy(int ny, int nx) {
  return NodePolicy<ExecSpace>({0, 0}, {ny, nx});
}

/// Runs f(j, i) for j in [j0, j1), i in [i0, i1), in parallel (f must write only its own
/// entries). On host spaces one task per row with the row as an inner loop (contiguous,
/// vectorisable: ~30 % faster than a two-dimensional range with Kokkos 3.4's OpenMP); on
/// devices a two-dimensional range, coalesced along i.
template <class ExecSpace, class F>
void for_each_node(const char* label, int j0, int j1, int i0, int i1, const F& f) {
  if constexpr (std::is_same_v<typename ExecSpace::memory_space, Kokkos::HostSpace>) {
    Kokkos::parallel_for(
        label, Kokkos::RangePolicy<ExecSpace>(j0, j1), KOKKOS_LAMBDA(const int j) {
          for (int i = i0; i < i1; ++i) f(j, i);
        });
  } else {
    Kokkos::parallel_for(label, NodePolicy<ExecSpace>({j0, i0}, {j1, i1}), f);
  }
}

template <class ExecSpace, class F>
void for_each_node(const char* label, int ny, int nx, const F& f) {
  for_each_node<ExecSpace>(label, 0, ny, 0, nx, f);
}

/// The symmetric operator described at the top of this file.
template <class MemorySpace>
struct StencilOperator {
  int nx = 0;
  int ny = 0;
  NodeFieldDouble<MemorySpace> storage;  ///< (ny, nx): coefficient of p_n alone
  NodeFieldDouble<MemorySpace> face_x;   ///< (ny, nx+1)
  NodeFieldDouble<MemorySpace> face_y;   ///< (ny+1, nx)
  NodeFieldDouble<MemorySpace> rising;   ///< (ny+1, nx+1) for nine points, else extent 0
  NodeFieldDouble<MemorySpace> falling;  ///< (ny+1, nx+1) for nine points, else extent 0
  NodeMask<MemorySpace> fixed;           ///< (ny, nx) 1 = Dirichlet node; extent 0 when there are none

  KOKKOS_INLINE_FUNCTION bool has_fixed_nodes() const { return fixed.extent(0) > 0; }
  KOKKOS_INLINE_FUNCTION bool nine_point() const { return rising.extent(0) > 0; }

  /// Zero-initialised storage for an nx×ny operator.
  static StencilOperator allocate(int nx, int ny, bool nine_point, bool with_fixed_nodes, const std::string& label) {
    StencilOperator op;
    op.nx = nx;
    op.ny = ny;
    op.storage = NodeFieldDouble<MemorySpace>(label + ".storage", ny, nx);
    op.face_x = NodeFieldDouble<MemorySpace>(label + ".face_x", ny, nx + 1);
    op.face_y = NodeFieldDouble<MemorySpace>(label + ".face_y", ny + 1, nx);
    if (nine_point) {
      op.rising = NodeFieldDouble<MemorySpace>(label + ".rising", ny + 1, nx + 1);
      op.falling = NodeFieldDouble<MemorySpace>(label + ".falling", ny + 1, nx + 1);
    }
    if (with_fixed_nodes) op.fixed = NodeMask<MemorySpace>(label + ".fixed", ny, nx);
    return op;
  }
};

namespace stencil_detail {

/// The couplings of node (j, i) and its neighbours' indices (clamped at walls, where the
/// coefficient is zero). Diagonal entries are zero for a five-point operator.
struct Neighbourhood {
  double west, east, south, north, south_west, south_east, north_west, north_east;
  int iw, ie, js, jn;
  KOKKOS_INLINE_FUNCTION double sum() const {
    return west + east + south + north + south_west + south_east + north_west + north_east;
  }
};

template <class Op>
KOKKOS_INLINE_FUNCTION Neighbourhood neighbourhood(const Op& op, bool nine, int j, int i) {
  Neighbourhood c{
      op.face_x(j, i),   op.face_x(j, i + 1),       op.face_y(j, i),   op.face_y(j + 1, i),      0.0, 0.0, 0.0, 0.0,
      i > 0 ? i - 1 : i, i + 1 < op.nx ? i + 1 : i, j > 0 ? j - 1 : j, j + 1 < op.ny ? j + 1 : j};
  if (nine) {
    c.south_west = op.rising(j, i), c.north_east = op.rising(j + 1, i + 1);
    c.south_east = op.falling(j, i + 1), c.north_west = op.falling(j + 1, i);
  }
  return c;
}

/// Σ_c conductance_c · x_nb(c).
template <class X>
KOKKOS_INLINE_FUNCTION double coupled_sum(const Neighbourhood& c, const X& x, int j, int i) {
  return c.west * x(j, c.iw) + c.east * x(j, c.ie) + c.south * x(c.js, i) + c.north * x(c.jn, i) +
         c.south_west * x(c.js, c.iw) + c.south_east * x(c.js, c.ie) + c.north_west * x(c.jn, c.iw) +
         c.north_east * x(c.jn, c.ie);
}

/// Whether (j, i) is a fixed node of an operator with a mask (`masked`).
template <class Op>
KOKKOS_INLINE_FUNCTION bool fixed_at(const Op& op, bool masked, int j, int i) {
  return masked && op.fixed(j, i) != 0;
}

/// (A x)_n in the difference form, which stays accurate when storage ≪ Σ conductances.
template <class Op, class X>
KOKKOS_INLINE_FUNCTION double apply_at(const Op& op, bool nine, bool masked, const X& x, int j, int i) {
  const double xc = x(j, i);
  if (fixed_at(op, masked, j, i)) return op.storage(j, i) * xc;
  const Neighbourhood c = neighbourhood(op, nine, j, i);
  double s = op.storage(j, i) * xc + c.west * (xc - x(j, c.iw)) + c.east * (xc - x(j, c.ie)) +
             c.south * (xc - x(c.js, i)) + c.north * (xc - x(c.jn, i));
  if (nine)
    s += c.south_west * (xc - x(c.js, c.iw)) + c.south_east * (xc - x(c.js, c.ie)) +
         c.north_west * (xc - x(c.jn, c.iw)) + c.north_east * (xc - x(c.jn, c.ie));
  return s;
}

/// The point Gauss–Seidel (Jacobi) value of node n: solves row n for x_n, neighbours fixed.
template <class Op, class B, class X>
KOKKOS_INLINE_FUNCTION double relaxed_value(const Op& op, bool nine, bool masked, const B& b, const X& x, int j,
                                            int i) {
  if (fixed_at(op, masked, j, i)) return b(j, i) / op.storage(j, i);
  const Neighbourhood c = neighbourhood(op, nine, j, i);
  return (b(j, i) + coupled_sum(c, x, j, i)) / (op.storage(j, i) + c.sum());
}

}  // namespace stencil_detail

/// Ax = A·x.
template <class ExecSpace, class Mem>
void apply_operator(const StencilOperator<Mem>& op, const NodeFieldDouble<Mem>& x, const NodeFieldDouble<Mem>& Ax) {
  const bool nine = op.nine_point(), masked = op.has_fixed_nodes();
  for_each_node<ExecSpace>(
      "grt::apply_operator", op.ny, op.nx,
      KOKKOS_LAMBDA(const int j, const int i) { Ax(j, i) = stencil_detail::apply_at(op, nine, masked, x, j, i); });
}

/// r = b − A·x.
template <class ExecSpace, class Mem>
void compute_residual(const StencilOperator<Mem>& op, const NodeFieldDouble<Mem>& b, const NodeFieldDouble<Mem>& x,
                      const NodeFieldDouble<Mem>& r) {
  const bool nine = op.nine_point(), masked = op.has_fixed_nodes();
  for_each_node<ExecSpace>(
      "grt::compute_residual", op.ny, op.nx, KOKKOS_LAMBDA(const int j, const int i) {
        r(j, i) = b(j, i) - stencil_detail::apply_at(op, nine, masked, x, j, i);
      });
}

/// One weighted Jacobi sweep: x_out = x_in + weight · D⁻¹ (b − A x_in), D the diagonal of A.
template <class ExecSpace, class Mem>
void jacobi_sweep(const StencilOperator<Mem>& op, const NodeFieldDouble<Mem>& b, const NodeFieldDouble<Mem>& x_in,
                  const NodeFieldDouble<Mem>& x_out, double weight) {
  const bool nine = op.nine_point(), masked = op.has_fixed_nodes();
  for_each_node<ExecSpace>(
      "grt::jacobi_sweep", op.ny, op.nx, KOKKOS_LAMBDA(const int j, const int i) {
        const double x = x_in(j, i);
        x_out(j, i) = x + weight * (stencil_detail::relaxed_value(op, nine, masked, b, x_in, j, i) - x);
      });
}

/// Gauss–Seidel colours. Five points: red–black, colour (i + j) mod 2 (red = 0). Nine points:
/// four colours, (i mod 2) + 2 (j mod 2). Nodes of one colour are never coupled, so each colour
/// is updated in parallel and the result does not depend on the order or the threads.
KOKKOS_INLINE_FUNCTION int colour_count(bool nine_point) {
  return nine_point ? 4 : 2;
}

namespace stencil_detail {

/// The rows of one Gauss–Seidel colour, each updated by one thread with the row as an inner
/// loop: nine points, every other row (those of the colour's parity); five points, every row,
/// the nodes of the colour alternating along it.
template <class Mem>
KOKKOS_INLINE_FUNCTION int colour_row_count(const StencilOperator<Mem>& op) {
  return op.nine_point() ? (op.ny + 1) / 2 : op.ny;
}
template <class Mem>
KOKKOS_INLINE_FUNCTION void update_colour_row(const StencilOperator<Mem>& op, const NodeFieldDouble<Mem>& b,
                                              const NodeFieldDouble<Mem>& x, int colour, int row) {
  const bool nine = op.nine_point(), masked = op.has_fixed_nodes();
  const int j = nine ? 2 * row + (colour >> 1) : row;
  if (j >= op.ny) return;
  for (int i = nine ? (colour & 1) : (j + colour) & 1; i < op.nx; i += 2)
    x(j, i) = relaxed_value(op, nine, masked, b, x, j, i);
}

/// The nodes of one Gauss–Seidel colour one by one, for device threads: node k of the colour
/// and its update (nothing for the k that fall beyond the grid).
template <class Mem>
KOKKOS_INLINE_FUNCTION int colour_node_count(const StencilOperator<Mem>& op) {
  return op.nine_point() ? ((op.ny + 1) / 2) * ((op.nx + 1) / 2) : op.ny * ((op.nx + 1) / 2);
}
template <class Mem>
KOKKOS_INLINE_FUNCTION void update_colour_node(const StencilOperator<Mem>& op, const NodeFieldDouble<Mem>& b,
                                               const NodeFieldDouble<Mem>& x, int colour, int k) {
  const int half_nx = (op.nx + 1) / 2, h = k % half_nx;
  const bool nine = op.nine_point(), masked = op.has_fixed_nodes();
  const int j = nine ? 2 * (k / half_nx) + (colour >> 1) : k / half_nx;
  const int i = nine ? 2 * h + (colour & 1) : 2 * h + ((j + colour) & 1);
  if (i < op.nx && j < op.ny) x(j, i) = relaxed_value(op, nine, masked, b, x, j, i);
}

}  // namespace stencil_detail

/// Gauss–Seidel update of every node of `colour`, in place: on host spaces a row per task
/// (update_colour_row), on devices a thread per node of the colour (coalesced along i).
template <class ExecSpace, class Mem>
void gauss_seidel_colour(const StencilOperator<Mem>& op, const NodeFieldDouble<Mem>& b, const NodeFieldDouble<Mem>& x,
                         int colour) {
  if constexpr (std::is_same_v<Mem, Kokkos::HostSpace>) {
    Kokkos::parallel_for("grt::gauss_seidel_colour",
                         Kokkos::RangePolicy<ExecSpace>(0, stencil_detail::colour_row_count(op)),
                         [=](const int row) { stencil_detail::update_colour_row(op, b, x, colour, row); });
  } else {
    Kokkos::parallel_for(
        "grt::gauss_seidel_colour", Kokkos::RangePolicy<ExecSpace>(0, stencil_detail::colour_node_count(op)),
        KOKKOS_LAMBDA(const int k) { stencil_detail::update_colour_node(op, b, x, colour, k); });
  }
}

/// One Gauss–Seidel sweep over all colours: in increasing colour order (red first), or
/// decreasing when `reversed`. A symmetric multigrid cycle reverses the pre-sweep's order in
/// its post-sweep.
template <class ExecSpace, class Mem>
void gauss_seidel_sweep(const StencilOperator<Mem>& op, const NodeFieldDouble<Mem>& b, const NodeFieldDouble<Mem>& x,
                        bool reversed = false) {
  const int colours = colour_count(op.nine_point());
  for (int c = 0; c < colours; ++c) gauss_seidel_colour<ExecSpace>(op, b, x, reversed ? colours - 1 - c : c);
}

/// v = 0 at the fixed nodes of op (no-op without fixed nodes).
template <class ExecSpace, class Mem>
void zero_fixed_nodes(const StencilOperator<Mem>& op, const NodeFieldDouble<Mem>& v) {
  if (!op.has_fixed_nodes()) return;
  const auto fixed = op.fixed;
  for_each_node<ExecSpace>(
      "grt::zero_fixed_nodes", op.ny, op.nx, KOKKOS_LAMBDA(const int j, const int i) {
        if (fixed(j, i) != 0) v(j, i) = 0.0;
      });
}

// ---------------------------------------------------------------------------------------------
// Vector operations on node fields (deterministic reductions)

/// Σ_n a_n b_n in a fixed order.
template <class ExecSpace, class Mem>
double node_dot(const NodeFieldDouble<Mem>& a, const NodeFieldDouble<Mem>& b) {
  const std::size_t nx = a.extent(1);
  return deterministic_sum<ExecSpace>(
      "grt::node_dot", a.extent(0) * nx,
      KOKKOS_LAMBDA(const std::size_t k) { return a(k / nx, k % nx) * b(k / nx, k % nx); });
}

/// Euclidean norm √(Σ_n a_n²), deterministic.
template <class ExecSpace, class Mem>
double node_norm(const NodeFieldDouble<Mem>& a) {
  return math::sqrt(node_dot<ExecSpace>(a, a));
}

/// y = alpha·x + beta·y.
template <class ExecSpace, class Mem>
void node_axpby(double alpha, const NodeFieldDouble<Mem>& x, double beta, const NodeFieldDouble<Mem>& y) {
  for_each_node<ExecSpace>(
      "grt::node_axpby", int(y.extent(0)), int(y.extent(1)),
      KOKKOS_LAMBDA(const int j, const int i) { y(j, i) = alpha * x(j, i) + beta * y(j, i); });
}

}  // namespace grt
