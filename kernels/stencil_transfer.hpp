#pragma once
// Grid transfer and Galerkin coarse operators for the pressure operator of
// kernels/stencil.hpp, on grids of ANY size.
//
// Coarse grid, per axis with n ≥ 3 nodes: (n + 1)/2 coarse nodes (integer division), coarse
// node c on fine node f(c) = 2c, except the last, which sits on the last fine node n − 1. For
// odd n this is the usual every-other-node grid; for even n the last coarse interval spans
// three fine intervals instead of two. (Keeping a single fine interval there instead would
// compound over the levels into cells 16× thinner than their neighbours, which a point smoother
// cannot handle; 3 : 2 stays bounded.) Axes with n ≤ 2 map onto themselves. A fine node lies in
// the coarse interval [lower_of, upper_of] and is interpolated from those two coarse nodes
// along each axis.
//
// Transfers: prolongation P interpolates a coarse field to the fine grid; restriction is
// exactly Pᵀ. The operator is integrated over control volumes, so residuals are integrals
// and Pᵀ is the right restriction for them (full weighting in control-volume form).
// - BilinearTransfer: linear along each axis (restrict_full_weighting, prolongate_bilinear);
//   exact for linear functions.
// - OperatorTransfer: operator-dependent, for coefficients that jump (multigrid uses it).
// Both preserve constants: the weights of every fine node sum to 1.
//
// Coarse operator: the Galerkin product A_c = Pᵀ A P (coarsen_operator), nine points,
// assembled coarse cell by coarse cell from the fine couplings inside the cell, without
// atomics. Its row sums are Pᵀ(A·1), so the coarse storage is the restricted fine storage.

#include <Kokkos_Core.hpp>

#include <string>

#include "kernels/kokkos_compat.hpp"
#include "kernels/stencil.hpp"

namespace grt {

/// One axis of the coarse grid (see the top of this file).
struct CoarseAxis {
  int fine_n = 1;
  int coarse_n = 1;

  static CoarseAxis for_fine(int fine_n) { return {fine_n, coarsens(fine_n) ? (fine_n + 1) / 2 : fine_n}; }
  /// Whether this axis gets fewer nodes by coarsening.
  static bool coarsens(int fine_n) { return fine_n >= 3; }

  /// f(c): 2c, and the last coarse node on the last fine node.
  KOKKOS_INLINE_FUNCTION int fine_of(int c) const { return c == coarse_n - 1 ? fine_n - 1 : 2 * c; }
  /// The coarse interval [lower, upper] holding fine node k.
  KOKKOS_INLINE_FUNCTION int lower_of(int k) const { return coarse_n < 2 ? 0 : min_of(k / 2, coarse_n - 2); }
  KOKKOS_INLINE_FUNCTION int upper_of(int k) const { return coarse_n < 2 ? 0 : lower_of(k) + 1; }
  /// Linear interpolation: the weight of the upper coarse node at fine node k.
  KOKKOS_INLINE_FUNCTION double linear_upper_weight(int k) const {
    if (coarse_n < 2) return 0.0;
    const int a = fine_of(lower_of(k)), b = fine_of(upper_of(k));
    const double inverse_length[4] = {0.0, 1.0, 0.5, 1.0 / 3.0};  // b − a ∈ {1, 2, 3}
    return double(k - a) * inverse_length[b - a];
  }
  /// The fine nodes interpolated from coarse node c: [support_begin, support_end].
  KOKKOS_INLINE_FUNCTION int support_begin(int c) const { return c > 0 ? fine_of(c - 1) + 1 : 0; }
  KOKKOS_INLINE_FUNCTION int support_end(int c) const { return c + 1 < coarse_n ? fine_of(c + 1) - 1 : fine_n - 1; }
};

namespace stencil_detail {

/// Weights w[0..3] of the coarse parents (jl, il), (jl, ih), (jh, il), (jh, ih) of a fine
/// node from interpolation along grid lines: along x from the values interpolated along y on
/// the two coarse columns, and along y from those interpolated along x on the two coarse
/// rows, averaged (symmetric in x and y; for linear weights both are the bilinear value).
/// wx, wy: upper weights at the node itself; wy_l, wy_h on the lower/upper coarse column;
/// wx_l, wx_h on the lower/upper coarse row. The four weights sum to 1.
KOKKOS_INLINE_FUNCTION void line_weights(double wx, double wy, double wy_l, double wy_h, double wx_l, double wx_h,
                                         double* w) {
  w[0] = 0.5 * ((1.0 - wx) * (1.0 - wy_l) + (1.0 - wy) * (1.0 - wx_l));
  w[1] = 0.5 * (wx * (1.0 - wy_h) + (1.0 - wy) * wx_l);
  w[2] = 0.5 * ((1.0 - wx) * wy_l + wy * (1.0 - wx_h));
  w[3] = 0.5 * (wx * wy_h + wy * wx_h);
}

}  // namespace stencil_detail

/// Bilinear transfer: linear interpolation along each axis. A transfer gives the weight of
/// parent `slot` (0..3 for (jl, il), (jl, ih), (jh, il), (jh, ih)) of fine node (j, i).
struct BilinearTransfer {
  static constexpr bool separable = true;  ///< weight = (weight along y) × (weight along x)
  CoarseAxis ax, ay;
  KOKKOS_INLINE_FUNCTION double weight(int j, int i, int slot) const {
    const double wx = ax.linear_upper_weight(i), wy = ay.linear_upper_weight(j);
    return ((slot & 1) ? wx : 1.0 - wx) * ((slot & 2) ? wy : 1.0 - wy);
  }
};

/// Operator-dependent transfer (compute_operator_transfer), after Alcouffe, Brandt, Dendy and
/// Painter (1981) and Dendy's black-box multigrid:
/// - on a grid line between two coarse nodes the interpolated error keeps the flux through the
///   fine couplings continuous (couplings collapsed onto the line), so across a packing edge
///   it jumps in the low-permeability half-cell, not in the bubble; linear interpolation
///   would put half the jump where the conductance is ~10³ times higher;
/// - a node in the middle of a coarse cell takes the value that zeroes its own residual given
///   its interpolated neighbours (storage left out, so constants stay exact);
/// - where that does not apply (the three-interval cells of even sizes, no conductance at
///   all) the line rule of stencil_detail::line_weights is used.
/// Only positive conductances enter the weights, so they lie in [0, 1] and sum to 1.
template <class MemorySpace>
struct OperatorTransfer {
  using Weights = Kokkos::View<double** [4], Kokkos::LayoutRight, MemorySpace>;
  static constexpr bool separable = false;
  CoarseAxis ax, ay;
  Weights parent_weights;                       ///< (ny, nx, 4): the weights of Parents::w
  NodeFieldDouble<MemorySpace> upper_x_weight;  ///< (ny, nx): line weight of the upper coarse node along x
  NodeFieldDouble<MemorySpace> upper_y_weight;  ///< (ny, nx): along y

  static OperatorTransfer allocate(int fine_nx, int fine_ny, const std::string& label) {
    return {CoarseAxis::for_fine(fine_nx), CoarseAxis::for_fine(fine_ny), Weights(label + ".weights", fine_ny, fine_nx),
            NodeFieldDouble<MemorySpace>(label + ".upper_x", fine_ny, fine_nx),
            NodeFieldDouble<MemorySpace>(label + ".upper_y", fine_ny, fine_nx)};
  }
  KOKKOS_INLINE_FUNCTION double weight(int j, int i, int slot) const { return parent_weights(j, i, slot); }
};

namespace stencil_detail {

/// The four coarse parents of a fine node, and their prolongation weights w[0..3] for
/// (jl, il), (jl, ih), (jh, il), (jh, ih).
struct Parents {
  int jl, jh, il, ih;
  double w[4];
};

template <class Transfer>
KOKKOS_INLINE_FUNCTION Parents parents(const Transfer& t, int j, int i) {
  Parents p;
  p.il = t.ax.lower_of(i), p.ih = t.ax.upper_of(i), p.jl = t.ay.lower_of(j), p.jh = t.ay.upper_of(j);
  for (int k = 0; k < 4; ++k) p.w[k] = t.weight(j, i, k);
  return p;
}

/// P((j, i), (J, I)): the weight of coarse node (J, I) at fine node (j, i).
KOKKOS_INLINE_FUNCTION double weight_of(const Parents& p, int J, int I) {
  return (p.jl == J ? (p.il == I ? p.w[0] : 0.0) + (p.ih == I ? p.w[1] : 0.0) : 0.0) +
         (p.jh == J ? (p.il == I ? p.w[2] : 0.0) + (p.ih == I ? p.w[3] : 0.0) : 0.0);
}

/// Largest support of a coarse node along an axis: two fine intervals below, three above.
inline constexpr int support_nodes = 5;

/// Σ_k P(k, (J, I)) · value(j, i) over the fine nodes of coarse node (J, I)'s support, reading
/// only the weight of (J, I) at each: its slot among the node's parents is 2·(high row) +
/// (high column), found once per row and column of the support.
template <class Transfer, class Value>
KOKKOS_INLINE_FUNCTION double transpose_gather(const Transfer& t, int J, int I, const Value& value) {
  const int j0 = t.ay.support_begin(J), j1 = t.ay.support_end(J), i0 = t.ax.support_begin(I), i1 = t.ax.support_end(I);
  // Bit 0: (J, I) is the lower parent along the axis, bit 1: the upper (both on a one-node axis).
  int rows[support_nodes], columns[support_nodes];
  for (int j = j0; j <= j1; ++j) rows[j - j0] = (t.ay.lower_of(j) == J ? 1 : 0) | (t.ay.upper_of(j) == J ? 2 : 0);
  for (int i = i0; i <= i1; ++i) columns[i - i0] = (t.ax.lower_of(i) == I ? 1 : 0) | (t.ax.upper_of(i) == I ? 2 : 0);
  double sum = 0.0;
  if constexpr (Transfer::separable) {
    // Weight of (J, I) along each axis at each node of the support, then their products.
    auto along = [](const CoarseAxis& axis, int k, int bits) {
      const double upper = axis.linear_upper_weight(k);
      return ((bits & 1) ? 1.0 - upper : 0.0) + ((bits & 2) ? upper : 0.0);
    };
    double wy[support_nodes], wx[support_nodes];
    for (int j = j0; j <= j1; ++j) wy[j - j0] = along(t.ay, j, rows[j - j0]);
    for (int i = i0; i <= i1; ++i) wx[i - i0] = along(t.ax, i, columns[i - i0]);
    for (int j = j0; j <= j1; ++j) {
      double row_sum = 0.0;
      for (int i = i0; i <= i1; ++i) row_sum += wx[i - i0] * value(j, i);
      sum += wy[j - j0] * row_sum;
    }
  } else {
    for (int j = j0; j <= j1; ++j) {
      const int row = rows[j - j0];
      for (int i = i0; i <= i1; ++i) {
        const int column = columns[i - i0];
        double w = 0.0;
        if ((row & 1) && (column & 1)) w += t.weight(j, i, 0);
        if ((row & 1) && (column & 2)) w += t.weight(j, i, 1);
        if ((row & 2) && (column & 1)) w += t.weight(j, i, 2);
        if ((row & 2) && (column & 2)) w += t.weight(j, i, 3);
        sum += w * value(j, i);
      }
    }
  }
  return sum;
}

/// (Pᵀ fine)(J, I).
template <class Transfer, class Fine>
KOKKOS_INLINE_FUNCTION double restricted(const Transfer& t, const Fine& fine, int J, int I) {
  return transpose_gather(t, J, I, [&](int j, int i) { return fine(j, i); });
}

/// (P coarse)(j, i).
template <class Transfer, class Coarse>
KOKKOS_INLINE_FUNCTION double prolongated(const Transfer& t, const Coarse& coarse, int j, int i) {
  const Parents p = parents(t, j, i);
  return p.w[0] * coarse(p.jl, p.il) + p.w[1] * coarse(p.jl, p.ih) + p.w[2] * coarse(p.jh, p.il) +
         p.w[3] * coarse(p.jh, p.ih);
}

/// Flux-continuous interpolation along a line of `count` (1..3) conductances t[0..count−1]
/// from the lower coarse node (0) to the upper one (count): the share of the line's resistance
/// Σ 1/t between the lower node and position k. In product form, so that a zero conductance
/// (infinite resistance) needs no special case; `linear` when two or more are zero.
KOKKOS_INLINE_FUNCTION double flux_upper_weight(const double* t, int count, int k, double linear) {
  double share = 0.0, total = 0.0;
  for (int m = 0; m < count; ++m) {
    double others = 1.0;
    for (int n = 0; n < count; ++n)
      if (n != m) others *= t[n];
    total += others;
    if (m < k) share += others;
  }
  return total > 0.0 ? share / total : linear;
}

KOKKOS_INLINE_FUNCTION double positive(double v) {
  return v > 0.0 ? v : 0.0;
}

}  // namespace stencil_detail

namespace stencil_detail {

/// The line weights of compute_operator_transfer at fine node (j, i): flux-continuous along the
/// node's coarse interval in x and in y.
template <class Mem>
struct TransferLineWeights {
  StencilOperator<Mem> op;
  OperatorTransfer<Mem> transfer;

  /// A coupling's positive part on a diagonal array, or 0 for five points.
  KOKKOS_INLINE_FUNCTION double diagonal(const NodeFieldDouble<Mem>& d, int j, int i) const {
    return op.nine_point() ? positive(d(j, i)) : 0.0;
  }
  // The couplings of node (j, i) towards its lower and upper neighbours along x (or y),
  // diagonals collapsed onto the line (positive parts; padded arrays, so no wall checks).
  KOKKOS_INLINE_FUNCTION double towards_lower_x(int j, int i) const {
    return positive(op.face_x(j, i)) + diagonal(op.rising, j, i) + diagonal(op.falling, j + 1, i);
  }
  KOKKOS_INLINE_FUNCTION double towards_upper_x(int j, int i) const {
    return positive(op.face_x(j, i + 1)) + diagonal(op.rising, j + 1, i + 1) + diagonal(op.falling, j, i + 1);
  }
  KOKKOS_INLINE_FUNCTION double towards_lower_y(int j, int i) const {
    return positive(op.face_y(j, i)) + diagonal(op.rising, j, i) + diagonal(op.falling, j, i + 1);
  }
  KOKKOS_INLINE_FUNCTION double towards_upper_y(int j, int i) const {
    return positive(op.face_y(j + 1, i)) + diagonal(op.rising, j + 1, i + 1) + diagonal(op.falling, j + 1, i);
  }

  KOKKOS_INLINE_FUNCTION void operator()(const int j, const int i) const {
    const auto &ax = transfer.ax, &ay = transfer.ay;
    // Line conductances between fine nodes a..b as the interior nodes of the line see them.
    double t[3];
    const int a = ax.fine_of(ax.lower_of(i)), b = ax.fine_of(ax.upper_of(i));
    for (int m = a + 1; m <= b; ++m)
      t[m - a - 1] =
          m == a + 1 ? towards_lower_x(j, m)
                     : (m == b ? towards_upper_x(j, m - 1) : 0.5 * (towards_upper_x(j, m - 1) + towards_lower_x(j, m)));
    transfer.upper_x_weight(j, i) = flux_upper_weight(t, b - a, i - a, ax.linear_upper_weight(i));
    const int c = ay.fine_of(ay.lower_of(j)), d = ay.fine_of(ay.upper_of(j));
    for (int m = c + 1; m <= d; ++m)
      t[m - c - 1] =
          m == c + 1 ? towards_lower_y(m, i)
                     : (m == d ? towards_upper_y(m - 1, i) : 0.5 * (towards_upper_y(m - 1, i) + towards_lower_y(m, i)));
    transfer.upper_y_weight(j, i) = flux_upper_weight(t, d - c, j - c, ay.linear_upper_weight(j));
  }
};

/// The parent weights of compute_operator_transfer at fine node (j, i), from the line weights.
template <class Mem>
struct TransferParentWeights {
  StencilOperator<Mem> op;
  OperatorTransfer<Mem> transfer;

  KOKKOS_INLINE_FUNCTION void operator()(const int j, const int i) const {
    const auto &ax = transfer.ax, &ay = transfer.ay;
    const auto &wx = transfer.upper_x_weight, &wy = transfer.upper_y_weight;
    const int il = ax.lower_of(i), ih = ax.upper_of(i), jl = ay.lower_of(j), jh = ay.upper_of(j);
    const int cl = ax.fine_of(il), ch = ax.fine_of(ih), rl = ay.fine_of(jl), rh = ay.fine_of(jh);
    double v[4];
    line_weights(wx(j, i), wy(j, i), wy(j, cl), wy(j, ch), wx(rl, i), wx(rh, i), v);
    // The middle of a two-by-two-interval cell: zero residual given its eight neighbours
    // (four interpolated along the cell's edges, four coarse corners).
    const bool centre = cl == i - 1 && ch == i + 1 && rl == j - 1 && rh == j + 1;
    const auto c = neighbourhood(op, op.nine_point(), j, i);
    const double west = positive(c.west), east = positive(c.east), south = positive(c.south), north = positive(c.north),
                 sw = positive(c.south_west), se = positive(c.south_east), nw = positive(c.north_west),
                 ne = positive(c.north_east);
    const double sum = west + east + south + north + sw + se + nw + ne;
    if (centre && sum > 0.0) {
      const double yw = wy(j, i - 1), ye = wy(j, i + 1), xs = wx(j - 1, i), xn = wx(j + 1, i);
      v[0] = (sw + west * (1.0 - yw) + south * (1.0 - xs)) / sum;
      v[1] = (se + east * (1.0 - ye) + south * xs) / sum;
      v[2] = (nw + west * yw + north * (1.0 - xn)) / sum;
      v[3] = (ne + east * ye + north * xn) / sum;
    }
    for (int k = 0; k < 4; ++k) transfer.parent_weights(j, i, k) = v[k];
  }
};

}  // namespace stencil_detail

/// Fills the operator-dependent weights of `transfer` from the couplings of `fine` (see
/// OperatorTransfer): the line weights, then the parent weights from them. Fixed nodes need
/// nothing special: their coarse values are zero, and the conductances to them make the
/// interpolant decay towards the open wall as the flux does.
template <class ExecSpace, class Mem>
void compute_operator_transfer(const StencilOperator<Mem>& fine, const OperatorTransfer<Mem>& transfer) {
  const int ny = transfer.ay.fine_n, nx = transfer.ax.fine_n;
  for_each_node<ExecSpace>("grt::compute_operator_transfer::lines", ny, nx,
                           stencil_detail::TransferLineWeights<Mem>{fine, transfer});
  for_each_node<ExecSpace>("grt::compute_operator_transfer::nodes", ny, nx,
                           stencil_detail::TransferParentWeights<Mem>{fine, transfer});
}

/// Restriction coarse = Pᵀ fine with the transpose of `transfer`'s prolongation.
template <class ExecSpace, class Transfer, class Mem>
void restrict_transpose(const Transfer& transfer, const NodeFieldDouble<Mem>& fine,
                        const NodeFieldDouble<Mem>& coarse) {
  for_each_node<ExecSpace>(
      "grt::restrict_transpose", transfer.ay.coarse_n, transfer.ax.coarse_n,
      KOKKOS_LAMBDA(const int J, const int I) { coarse(J, I) = stencil_detail::restricted(transfer, fine, J, I); });
}

/// Prolongation fine = P coarse, or fine += P coarse when `add` (the multigrid correction).
template <class ExecSpace, class Transfer, class Mem>
void prolongate(const Transfer& transfer, const NodeFieldDouble<Mem>& coarse, const NodeFieldDouble<Mem>& fine,
                bool add) {
  for_each_node<ExecSpace>(
      "grt::prolongate", transfer.ay.fine_n, transfer.ax.fine_n, KOKKOS_LAMBDA(const int j, const int i) {
        const double value = stencil_detail::prolongated(transfer, coarse, j, i);
        fine(j, i) = add ? fine(j, i) + value : value;
      });
}

/// Full-weighting restriction of an INTEGRATED quantity (a residual of the control-volume
/// operator): coarse = Pᵀ fine with P the bilinear prolongation. On a uniform interior this is
/// 4× the classical point-value full weighting [1 2 1]⊗[1 2 1]/16 (4 = the area ratio); the
/// point-value form on any grid is diag(A_c)⁻¹ Pᵀ diag(A_f), and restricting the fine control
/// areas gives the coarse control areas exactly, so that form preserves constants.
template <class ExecSpace, class Mem>
void restrict_full_weighting(const NodeFieldDouble<Mem>& fine, const NodeFieldDouble<Mem>& coarse) {
  const BilinearTransfer t{CoarseAxis::for_fine(int(fine.extent(1))), CoarseAxis::for_fine(int(fine.extent(0)))};
  restrict_transpose<ExecSpace>(t, fine, coarse);
}

/// Bilinear prolongation (fine = P coarse, or += when `add`); exact for linear functions.
template <class ExecSpace, class Mem>
void prolongate_bilinear(const NodeFieldDouble<Mem>& coarse, const NodeFieldDouble<Mem>& fine, bool add) {
  const BilinearTransfer t{CoarseAxis::for_fine(int(fine.extent(1))), CoarseAxis::for_fine(int(fine.extent(0)))};
  prolongate<ExecSpace>(t, coarse, fine, add);
}

namespace stencil_detail {

/// The six corner pairs of a coarse cell with corners 0 = (J−1, I−1), 1 = (J−1, I),
/// 2 = (J, I−1), 3 = (J, I): bottom, top, left, right edge, rising and falling diagonal.
inline constexpr int cell_pairs = 6;
KOKKOS_INLINE_FUNCTION void cell_pair_products(const double* a, const double* b, double scale, double* out) {
  out[0] += scale * a[0] * b[1];
  out[1] += scale * a[2] * b[3];
  out[2] += scale * a[0] * b[2];
  out[3] += scale * a[1] * b[3];
  out[4] += scale * a[0] * b[3];
  out[5] += scale * a[1] * b[2];
}

/// Largest number of fine nodes along a coarse cell (three intervals).
inline constexpr int cell_nodes = 4;

}  // namespace stencil_detail

namespace stencil_detail {

/// The per-cell sums of coarsen_operator: (ny_c + 1, nx_c + 1, cell_pairs), entries outside
/// 1..n−1 zero (walls), so allocated zeroed once and reused.
template <class Mem>
using CoarseCellSums = Kokkos::View<double** [cell_pairs], Kokkos::LayoutRight, Mem>;

/// coarsen_operator's coarse storage and fixed mask at coarse node (J, I).
template <class Transfer, class Mem>
struct CoarseStorage {
  StencilOperator<Mem> fine, coarse;
  Transfer transfer;
  KOKKOS_INLINE_FUNCTION void operator()(const int J, const int I) const {
    if (fine.has_fixed_nodes()) coarse.fixed(J, I) = fine.fixed(transfer.ay.fine_of(J), transfer.ax.fine_of(I));
    coarse.storage(J, I) = transpose_gather(transfer, J, I, [&](int j, int i) { return fine.storage(j, i); });
  }
};

/// coarsen_operator's sums over coarse cell (J, I), J, I ≥ 1, for its six corner pairs.
template <class Transfer, class Mem>
struct CoarseCell {
  StencilOperator<Mem> fine;
  Transfer transfer;
  CoarseCellSums<Mem> cells;
  KOKKOS_INLINE_FUNCTION void operator()(const int J, const int I) const {
    const auto &ax = transfer.ax, &ay = transfer.ay;
    const int nxc = ax.coarse_n, nyc = ay.coarse_n;
    const int r0 = ay.fine_of(J - 1), r1 = ay.fine_of(J), c0 = ax.fine_of(I - 1), c1 = ax.fine_of(I);
    double phi[cell_nodes][cell_nodes][4];
    for (int y = 0; y <= r1 - r0; ++y)
      for (int x = 0; x <= c1 - c0; ++x) {
        const auto p = parents(transfer, r0 + y, c0 + x);
        phi[y][x][0] = weight_of(p, J - 1, I - 1);
        phi[y][x][1] = weight_of(p, J - 1, I);
        phi[y][x][2] = weight_of(p, J, I - 1);
        phi[y][x][3] = weight_of(p, J, I);
      }
    // Half of what lies on an inner coarse grid line belongs to the neighbouring cell.
    auto row_share = [&](int y) { return (y == 0 && J > 1) || (y == r1 - r0 && J < nyc - 1) ? 0.5 : 1.0; };
    auto column_share = [&](int x) { return (x == 0 && I > 1) || (x == c1 - c0 && I < nxc - 1) ? 0.5 : 1.0; };
    double a[cell_pairs] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    auto coupling = [&](double t, int ya, int xa, int yb, int xb, double share) {
      if (t == 0.0) return;
      double d[4];
      for (int k = 0; k < 4; ++k) d[k] = phi[ya][xa][k] - phi[yb][xb][k];
      cell_pair_products(d, d, share * t, a);
    };
    const bool nine = fine.nine_point();
    for (int y = 0; y <= r1 - r0; ++y)
      for (int x = 0; x <= c1 - c0; ++x) {
        const int j = r0 + y, i = c0 + x;
        cell_pair_products(phi[y][x], phi[y][x], row_share(y) * column_share(x) * fine.storage(j, i), a);
        if (x > 0) coupling(fine.face_x(j, i), y, x - 1, y, x, row_share(y));
        if (y > 0) coupling(fine.face_y(j, i), y - 1, x, y, x, column_share(x));
        if (nine && x > 0 && y > 0) {
          coupling(fine.rising(j, i), y - 1, x - 1, y, x, 1.0);
          coupling(fine.falling(j, i), y - 1, x, y, x - 1, 1.0);
        }
      }
    for (int k = 0; k < cell_pairs; ++k) cells(J, I, k) = -a[k];
  }
};

/// coarsen_operator's couplings at corner (J, I), J ≤ ny_c, I ≤ nx_c, from the cell sums.
template <class Mem>
struct CoarseCouplings {
  StencilOperator<Mem> coarse;
  CoarseCellSums<Mem> cells;
  KOKKOS_INLINE_FUNCTION void operator()(const int J, const int I) const {
    const int nxc = coarse.nx, nyc = coarse.ny;
    const bool inner_i = I > 0 && I<nxc, inner_j = J> 0 && J < nyc;
    // The edge J, I−1..I is the top of cell (J, I) and the bottom of cell (J + 1, I).
    if (J < nyc) coarse.face_x(J, I) = inner_i ? cells(J, I, 1) + cells(J + 1, I, 0) : 0.0;
    // The edge J−1..J, I is the right of cell (J, I) and the left of cell (J, I + 1).
    if (I < nxc) coarse.face_y(J, I) = inner_j ? cells(J, I, 3) + cells(J, I + 1, 2) : 0.0;
    coarse.rising(J, I) = inner_i && inner_j ? cells(J, I, 4) : 0.0;
    coarse.falling(J, I) = inner_i && inner_j ? cells(J, I, 5) : 0.0;
  }
};

}  // namespace stencil_detail

/// The Galerkin coarse operator A_c = Pᵀ A P of `transfer`, nine points, `coarse` allocated
/// with nine points for the transfer's coarse sizes and a mask iff `fine` has one.
///
/// In energy form, for coarse nodes a ≠ b:
///   (Pᵀ A P)_ab = Σ_c T_c (Δ_c φ_a)(Δ_c φ_b) + Σ_n S_n φ_a(n) φ_b(n),
/// c the fine couplings, Δ_c the difference across c, φ = columns of P, S the fine storage.
/// Every fine coupling and node lies in the closure of a coarse cell, so each cell sums its
/// own (halving what lies on an inner coarse grid line, shared with the next cell) for its six
/// corner pairs, and each coarse coupling then gathers from the one or two cells that share it.
/// The coarse conductance is −(Pᵀ A P)_ab; the coarse storage is Pᵀ S (the row sums, as P
/// preserves constants). A coarse node is fixed when the fine node under it is. The product
/// uses every fine coupling, those to fixed nodes included: on the vectors that vanish at fixed
/// nodes it is then the Galerkin product of the operator with the boundary value eliminated.
/// `cells`: scratch of stencil_detail::CoarseCellSums, zeroed when allocated, reusable.
template <class ExecSpace, class Transfer, class Mem>
void coarsen_operator(const StencilOperator<Mem>& fine, const Transfer& transfer, const StencilOperator<Mem>& coarse,
                      const stencil_detail::CoarseCellSums<Mem>& cells) {
  const int nxc = transfer.ax.coarse_n, nyc = transfer.ay.coarse_n;
  for_each_node<ExecSpace>("grt::coarsen_operator::storage", nyc, nxc,
                           stencil_detail::CoarseStorage<Transfer, Mem>{fine, coarse, transfer});
  for_each_node<ExecSpace>("grt::coarsen_operator::cells", 1, nyc, 1, nxc,
                           stencil_detail::CoarseCell<Transfer, Mem>{fine, transfer, cells});
  for_each_node<ExecSpace>("grt::coarsen_operator::couplings", nyc + 1, nxc + 1,
                           stencil_detail::CoarseCouplings<Mem>{coarse, cells});
}

/// The same with scratch of its own.
template <class ExecSpace, class Transfer, class Mem>
void coarsen_operator(const StencilOperator<Mem>& fine, const Transfer& transfer, const StencilOperator<Mem>& coarse) {
  coarsen_operator<ExecSpace>(fine, transfer, coarse,
                              stencil_detail::CoarseCellSums<Mem>("grt::coarsen_operator::cells",
                                                                  transfer.ay.coarse_n + 1, transfer.ax.coarse_n + 1));
}

}  // namespace grt
