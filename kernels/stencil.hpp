#pragma once
// Stencil kernels of the gas pressure operator on the node grid (DESIGN.md §1):
//
//   (A p)_n = storage_n · p_n + Σ_{faces f of n} conductance_f · (p_n − p_nb(f))
//
// Scaling: every row is INTEGRATED over node n's control volume (finite volumes around
// nodes), so for the gas equation storage_n = φ_n·A_n/Δt (m²/s) and conductance_f =
// K_f·(face length)/(node distance) (m²/s), and b is the integrated right-hand side. In this
// form A is symmetric on any grid (walls and non-uniform coarse levels included); dividing by
// A_n ("per area") would not be. A residual is then a control-volume integral too, which is
// why restriction is the plain transpose of prolongation (see restrict_full_weighting).
//
// Walls: face coefficients are stored with one padding face on each side, face_x(j, i) being
// the face between nodes (j, i−1) and (j, i) for i = 0..nx, and face_y(j, i) the face between
// (j−1, i) and (j, i) for j = 0..ny. The wall faces (i = 0, i = nx, j = 0, j = ny) are zero:
// zero normal flux. Kernels read the neighbour across a wall face at a clamped index, so they
// need no branches.
//
// Dirichlet ("open" wall) nodes: an optional `fixed` mask. eliminate_fixed_nodes turns a fixed
// node into a decoupled row (its faces zeroed, the coupling moved into the neighbour's
// storage, i.e. the boundary value p = 0 eliminated); with b = 0 there, every sweep keeps p = 0
// exactly. Multigrid must zero restricted residuals at coarse fixed nodes (zero_fixed_nodes).
//
// Coarse grids for ANY node count n along an axis: coarse node I sits on fine node
// f(I) = min(2I, n−1), so there are n/2 + 1 (integer division) coarse nodes. For odd n this is
// the usual every-other-node grid; for even n the last coarse interval is one fine interval
// long (the coarse grid is non-uniform there). Fine node k is a coarse node when k is even or
// k = n−1; otherwise it lies halfway between coarse nodes (k−1)/2 and (k+1)/2. Prolongation is
// linear interpolation on that grid in each direction (bilinear in 2D), exact for linear
// functions, so operator-based coarse levels (coarsen_operator) need no geometry at all.
//
// Everything is a per-node gather with one writer per entry, and sums go through
// grt::deterministic_sum: results are bit-identical for any thread count.

#include <Kokkos_Core.hpp>

#include <cstdint>
#include <string>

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

/// The symmetric five-point operator described at the top of this file.
template <class MemorySpace>
struct StencilOperator {
  int nx = 0;
  int ny = 0;
  NodeFieldDouble<MemorySpace> storage;  ///< (ny, nx): coefficient of p_n alone
  NodeFieldDouble<MemorySpace> face_x;   ///< (ny, nx+1): between (j, i−1) and (j, i); walls zero
  NodeFieldDouble<MemorySpace> face_y;   ///< (ny+1, nx): between (j−1, i) and (j, i); walls zero
  NodeMask<MemorySpace> fixed;           ///< (ny, nx) 1 = Dirichlet node; extent 0 when there are none

  bool has_fixed_nodes() const { return fixed.extent(0) > 0; }

  /// Zero-initialised storage for an nx×ny operator, with a fixed-node mask if asked for.
  static StencilOperator allocate(int nx, int ny, bool with_fixed_nodes, const std::string& label) {
    StencilOperator op;
    op.nx = nx;
    op.ny = ny;
    op.storage = NodeFieldDouble<MemorySpace>(label + ".storage", ny, nx);
    op.face_x = NodeFieldDouble<MemorySpace>(label + ".face_x", ny, nx + 1);
    op.face_y = NodeFieldDouble<MemorySpace>(label + ".face_y", ny + 1, nx);
    if (with_fixed_nodes) op.fixed = NodeMask<MemorySpace>(label + ".fixed", ny, nx);
    return op;
  }
};

namespace stencil_detail {

/// The four face coefficients of node (j, i) and its neighbours' indices (clamped at walls,
/// where the coefficient is zero).
struct Neighbourhood {
  double west, east, south, north;
  int iw, ie, js, jn;
};

template <class Op>
KOKKOS_INLINE_FUNCTION Neighbourhood neighbourhood(const Op& op, int j, int i) {
  return {op.face_x(j, i),   op.face_x(j, i + 1),       op.face_y(j, i),   op.face_y(j + 1, i),
          i > 0 ? i - 1 : i, i + 1 < op.nx ? i + 1 : i, j > 0 ? j - 1 : j, j + 1 < op.ny ? j + 1 : j};
}

/// (A x)_n in the difference form, which stays accurate when storage ≪ Σ conductances.
template <class Op, class X>
KOKKOS_INLINE_FUNCTION double apply_at(const Op& op, const X& x, int j, int i) {
  const Neighbourhood c = neighbourhood(op, j, i);
  const double xc = x(j, i);
  return op.storage(j, i) * xc + c.west * (xc - x(j, c.iw)) + c.east * (xc - x(j, c.ie)) + c.south * (xc - x(c.js, i)) +
         c.north * (xc - x(c.jn, i));
}

/// The point Gauss–Seidel (Jacobi) value of node n: solves row n for x_n, neighbours fixed.
template <class Op, class B, class X>
KOKKOS_INLINE_FUNCTION double relaxed_value(const Op& op, const B& b, const X& x, int j, int i) {
  const Neighbourhood c = neighbourhood(op, j, i);
  const double off = c.west * x(j, c.iw) + c.east * x(j, c.ie) + c.south * x(c.js, i) + c.north * x(c.jn, i);
  return (b(j, i) + off) / (op.storage(j, i) + c.west + c.east + c.south + c.north);
}

}  // namespace stencil_detail

/// Ax = A·x.
template <class ExecSpace, class Mem>
void apply_operator(const StencilOperator<Mem>& op, const NodeFieldDouble<Mem>& x, const NodeFieldDouble<Mem>& Ax) {
  Kokkos::parallel_for(
      "grt::apply_operator", node_policy<ExecSpace>(op.ny, op.nx),
      KOKKOS_LAMBDA(const int j, const int i) { Ax(j, i) = stencil_detail::apply_at(op, x, j, i); });
}

/// r = b − A·x.
template <class ExecSpace, class Mem>
void compute_residual(const StencilOperator<Mem>& op, const NodeFieldDouble<Mem>& b, const NodeFieldDouble<Mem>& x,
                      const NodeFieldDouble<Mem>& r) {
  Kokkos::parallel_for(
      "grt::compute_residual", node_policy<ExecSpace>(op.ny, op.nx),
      KOKKOS_LAMBDA(const int j, const int i) { r(j, i) = b(j, i) - stencil_detail::apply_at(op, x, j, i); });
}

/// One weighted Jacobi sweep: x_out = x_in + weight · D⁻¹ (b − A x_in), D the diagonal of A.
template <class ExecSpace, class Mem>
void jacobi_sweep(const StencilOperator<Mem>& op, const NodeFieldDouble<Mem>& b, const NodeFieldDouble<Mem>& x_in,
                  const NodeFieldDouble<Mem>& x_out, double weight) {
  Kokkos::parallel_for(
      "grt::jacobi_sweep", node_policy<ExecSpace>(op.ny, op.nx), KOKKOS_LAMBDA(const int j, const int i) {
        const double x = x_in(j, i);
        x_out(j, i) = x + weight * (stencil_detail::relaxed_value(op, b, x_in, j, i) - x);
      });
}

/// Node colours of the red–black ordering: red = (i + j) even.
enum class Colour : int { red = 0, black = 1 };

/// Gauss–Seidel update of every node of one colour, in place. The five-point stencil couples
/// only nodes of different colours, so the nodes of a colour are independent: the result does
/// not depend on the order (or the threads) in which they are visited.
template <class ExecSpace, class Mem>
void gauss_seidel_colour(const StencilOperator<Mem>& op, const NodeFieldDouble<Mem>& b, const NodeFieldDouble<Mem>& x,
                         Colour colour) {
  const int nx = op.nx, parity = int(colour);
  Kokkos::parallel_for(
      "grt::gauss_seidel_colour", node_policy<ExecSpace>(op.ny, (nx + 1) / 2), KOKKOS_LAMBDA(const int j, const int h) {
        const int i = 2 * h + ((j + parity) & 1);
        if (i < nx) x(j, i) = stencil_detail::relaxed_value(op, b, x, j, i);
      });
}

/// One red–black Gauss–Seidel sweep: `first` colour, then the other. Reversing the order of a
/// pre-sweep in the post-sweep makes a multigrid cycle a symmetric preconditioner.
template <class ExecSpace, class Mem>
void red_black_sweep(const StencilOperator<Mem>& op, const NodeFieldDouble<Mem>& b, const NodeFieldDouble<Mem>& x,
                     Colour first = Colour::red) {
  gauss_seidel_colour<ExecSpace>(op, b, x, first);
  gauss_seidel_colour<ExecSpace>(op, b, x, first == Colour::red ? Colour::black : Colour::red);
}

/// Turns the nodes of op.fixed into decoupled Dirichlet rows (boundary value 0): a free node's
/// conductance to a fixed neighbour moves into its storage (the known neighbour value drops
/// out of the row), a fixed node's storage becomes its whole diagonal, and every face with a
/// fixed end is zeroed. The operator stays symmetric positive definite.
template <class ExecSpace, class Mem>
void eliminate_fixed_nodes(const StencilOperator<Mem>& op) {
  const auto fixed = op.fixed;
  Kokkos::parallel_for(
      "grt::eliminate_fixed_nodes::storage", node_policy<ExecSpace>(op.ny, op.nx),
      KOKKOS_LAMBDA(const int j, const int i) {
        const auto c = stencil_detail::neighbourhood(op, j, i);
        const bool self = fixed(j, i) != 0;
        auto moved = [&](double conductance, int jn, int in) {
          return (self || fixed(jn, in) != 0) ? conductance : 0.0;
        };
        op.storage(j, i) +=
            moved(c.west, j, c.iw) + moved(c.east, j, c.ie) + moved(c.south, c.js, i) + moved(c.north, c.jn, i);
      });
  const int nx = op.nx, ny = op.ny;
  Kokkos::parallel_for(
      "grt::eliminate_fixed_nodes::faces", node_policy<ExecSpace>(ny + 1, nx + 1),
      KOKKOS_LAMBDA(const int j, const int i) {
        // face_x(j, i) joins (j, i−1) and (j, i); face_y(j, i) joins (j−1, i) and (j, i).
        if (j < ny && i > 0 && i < nx && (fixed(j, i - 1) != 0 || fixed(j, i) != 0)) op.face_x(j, i) = 0.0;
        if (i < nx && j > 0 && j < ny && (fixed(j - 1, i) != 0 || fixed(j, i) != 0)) op.face_y(j, i) = 0.0;
      });
}

/// v = 0 at the fixed nodes of op (no-op without fixed nodes).
template <class ExecSpace, class Mem>
void zero_fixed_nodes(const StencilOperator<Mem>& op, const NodeFieldDouble<Mem>& v) {
  if (!op.has_fixed_nodes()) return;
  const auto fixed = op.fixed;
  Kokkos::parallel_for(
      "grt::zero_fixed_nodes", node_policy<ExecSpace>(op.ny, op.nx), KOKKOS_LAMBDA(const int j, const int i) {
        if (fixed(j, i) != 0) v(j, i) = 0.0;
      });
}

// ---------------------------------------------------------------------------------------------
// Grid transfer

/// One axis of the coarse grid (see the top of this file): coarse node I on fine node f(I).
struct CoarseAxis {
  int fine_n = 1;
  int coarse_n = 1;

  static CoarseAxis for_fine(int fine_n) { return {fine_n, fine_n / 2 + 1}; }
  /// Whether this axis gets fewer nodes by coarsening (n = 1, 2 do not).
  static bool coarsens(int fine_n) { return fine_n >= 3; }

  KOKKOS_INLINE_FUNCTION int fine_of(int coarse) const { return min_of(2 * coarse, fine_n - 1); }
  KOKKOS_INLINE_FUNCTION bool halfway(int fine) const { return (fine & 1) != 0 && fine < fine_n - 1; }
  /// Prolongation weight P(fine, coarse): 1 on the coarse node itself, ½ for the two coarse
  /// neighbours of a halfway node, 0 otherwise.
  KOKKOS_INLINE_FUNCTION double weight(int fine, int coarse) const {
    const int d = fine - fine_of(coarse);
    return d == 0 ? 1.0 : ((d == 1 || d == -1) && halfway(fine) ? 0.5 : 0.0);
  }
  /// The coarse nodes interpolated at fine node k: value = w·c(lo) + (1 − w)·c(hi).
  KOKKOS_INLINE_FUNCTION void parents(int fine, int& lo, int& hi, double& w) const {
    if (halfway(fine)) {
      lo = (fine - 1) / 2, hi = (fine + 1) / 2, w = 0.5;
    } else {
      lo = hi = fine == fine_n - 1 ? coarse_n - 1 : fine / 2, w = 1.0;
    }
  }
};

namespace stencil_detail {

/// Σ_k P(k, (J, I)) · value(jf, if) over the 3×3 fine nodes around coarse node (J, I).
template <class Value>
KOKKOS_INLINE_FUNCTION double transpose_gather(const CoarseAxis& ax, const CoarseAxis& ay, int J, int I,
                                               const Value& value) {
  const int fi = ax.fine_of(I), fj = ay.fine_of(J);
  double sum = 0.0;
  for (int dj = -1; dj <= 1; ++dj) {
    const int jf = fj + dj;
    if (jf < 0 || jf >= ay.fine_n) continue;
    const double wy = ay.weight(jf, J);
    if (wy == 0.0) continue;
    for (int di = -1; di <= 1; ++di) {
      const int i_f = fi + di;
      if (i_f < 0 || i_f >= ax.fine_n) continue;
      const double wx = ax.weight(i_f, I);
      if (wx != 0.0) sum += wy * wx * value(jf, i_f);
    }
  }
  return sum;
}

/// Conductance of the fine faces joining fine nodes a < b (one or two faces) in series along
/// the axis, read by face(k) for the face between k−1 and k.
template <class Face>
KOKKOS_INLINE_FUNCTION double series(int a, int b, const Face& face) {
  if (b - a == 1) return face(b);
  const double t1 = face(a + 1), t2 = face(b), sum = t1 + t2;
  return sum > 0.0 ? t1 * t2 / sum : 0.0;
}

}  // namespace stencil_detail

/// Full-weighting restriction of an INTEGRATED quantity (a residual of the control-volume
/// operator): coarse = Pᵀ fine, the exact transpose of bilinear prolongation. On a uniform
/// interior this is 4× the classical point-value full weighting [1 2 1]⊗[1 2 1]/16 (4 = the
/// area ratio); the point-value form on any grid is diag(A_c)⁻¹ Pᵀ diag(A_f), and restricting
/// the fine control areas gives the coarse control areas exactly, so constants are preserved.
template <class ExecSpace, class Mem>
void restrict_full_weighting(const NodeFieldDouble<Mem>& fine, const NodeFieldDouble<Mem>& coarse) {
  const auto ax = CoarseAxis::for_fine(int(fine.extent(1))), ay = CoarseAxis::for_fine(int(fine.extent(0)));
  Kokkos::parallel_for(
      "grt::restrict_full_weighting", node_policy<ExecSpace>(ay.coarse_n, ax.coarse_n),
      KOKKOS_LAMBDA(const int J, const int I) {
        coarse(J, I) = stencil_detail::transpose_gather(ax, ay, J, I, [&](int j, int i) { return fine(j, i); });
      });
}

/// Bilinear prolongation: fine = P coarse, or fine += P coarse when `add` (the multigrid
/// correction). Preserves constants and linear functions exactly.
template <class ExecSpace, class Mem>
void prolongate_bilinear(const NodeFieldDouble<Mem>& coarse, const NodeFieldDouble<Mem>& fine, bool add) {
  const auto ax = CoarseAxis::for_fine(int(fine.extent(1))), ay = CoarseAxis::for_fine(int(fine.extent(0)));
  Kokkos::parallel_for(
      "grt::prolongate_bilinear", node_policy<ExecSpace>(ay.fine_n, ax.fine_n),
      KOKKOS_LAMBDA(const int j, const int i) {
        int i0, i1, j0, j1;
        double wx, wy;
        ax.parents(i, i0, i1, wx);
        ay.parents(j, j0, j1, wy);
        const double value = wy * (wx * coarse(j0, i0) + (1.0 - wx) * coarse(j0, i1)) +
                             (1.0 - wy) * (wx * coarse(j1, i0) + (1.0 - wx) * coarse(j1, i1));
        fine(j, i) = add ? fine(j, i) + value : value;
      });
}

/// The coarse operator by coefficient averaging, which keeps five points on every level and
/// follows strongly varying coefficients (κ jumps ~10³ between packing and bubbles):
/// - a coarse face's conductance is that of the fine faces it spans, in SERIES along the
///   flow direction (harmonic: a low-permeability half-cell throttles the flux) and in
///   PARALLEL across it (a sum over the fine rows the coarse face covers, weighted like the
///   prolongation, ½ for the rows halfway between coarse rows);
/// - coarse storage = Pᵀ (fine storage) (the row-sum-lumped Galerkin storage), leaving out fine
///   fixed nodes unless the coarse node is fixed itself;
/// - a coarse node is fixed when the fine node under it is, and is then eliminated.
/// For constant coefficients the coarse faces equal the fine ones, as rediscretising the
/// Laplacian would give; A_c·1 = Pᵀ(A·1) always (both are the restricted storage).
/// `coarse` must be allocated for CoarseAxis sizes, with a mask iff `fine` has one.
template <class ExecSpace, class Mem>
void coarsen_operator(const StencilOperator<Mem>& fine, const StencilOperator<Mem>& coarse) {
  const auto ax = CoarseAxis::for_fine(fine.nx), ay = CoarseAxis::for_fine(fine.ny);
  const bool with_fixed = fine.has_fixed_nodes();
  const auto fixed_f = fine.fixed, fixed_c = coarse.fixed;
  const auto fx = fine.face_x, fy = fine.face_y, storage_f = fine.storage;
  const int nxc = ax.coarse_n, nyc = ay.coarse_n;
  Kokkos::parallel_for(
      "grt::coarsen_operator", node_policy<ExecSpace>(nyc + 1, nxc + 1), KOKKOS_LAMBDA(const int J, const int I) {
        if (J < nyc && I < nxc) {
          const bool fixed = with_fixed && fixed_f(ay.fine_of(J), ax.fine_of(I)) != 0;
          if (with_fixed) fixed_c(J, I) = fixed ? 1 : 0;
          coarse.storage(J, I) = stencil_detail::transpose_gather(ax, ay, J, I, [&](int j, int i) {
            return (with_fixed && !fixed && fixed_f(j, i) != 0) ? 0.0 : storage_f(j, i);
          });
        }
        if (J < nyc) {  // x-face between coarse (J, I−1) and (J, I)
          double t = 0.0;
          if (I > 0 && I < nxc) {
            const int a = ax.fine_of(I - 1), b = ax.fine_of(I), fj = ay.fine_of(J);
            for (int jf = fj - 1; jf <= fj + 1; ++jf) {
              if (jf < 0 || jf >= ay.fine_n || ay.weight(jf, J) == 0.0) continue;
              t += ay.weight(jf, J) * stencil_detail::series(a, b, [&](int k) { return fx(jf, k); });
            }
          }
          coarse.face_x(J, I) = t;
        }
        if (I < nxc) {  // y-face between coarse (J−1, I) and (J, I)
          double t = 0.0;
          if (J > 0 && J < nyc) {
            const int a = ay.fine_of(J - 1), b = ay.fine_of(J), fi = ax.fine_of(I);
            for (int i_f = fi - 1; i_f <= fi + 1; ++i_f) {
              if (i_f < 0 || i_f >= ax.fine_n || ax.weight(i_f, I) == 0.0) continue;
              t += ax.weight(i_f, I) * stencil_detail::series(a, b, [&](int k) { return fy(k, i_f); });
            }
          }
          coarse.face_y(J, I) = t;
        }
      });
  if (with_fixed) eliminate_fixed_nodes<ExecSpace>(coarse);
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
  Kokkos::parallel_for(
      "grt::node_axpby", node_policy<ExecSpace>(int(y.extent(0)), int(y.extent(1))),
      KOKKOS_LAMBDA(const int j, const int i) { y(j, i) = alpha * x(j, i) + beta * y(j, i); });
}

}  // namespace grt
