// Grid transfer and Galerkin coarse operators on odd and even sizes: the coarse grid, bilinear
// prolongation exact for linear functions, restriction as its exact transpose, restricted
// control areas equal to the coarse ones, the operator-dependent transfer (flux continuity,
// constants, adjointness), the coarse operator equal to the dense product Pᵀ A P (five- and
// nine-point fine operators, with fixed walls), the series conductance of a layered medium;
// bitwise Serial vs the default space.

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "backends.hpp"
#include "kernels/stencil_transfer.hpp"
#include "stencil_runs.hpp"

namespace {

using grt::CoarseAxis;
using grt::test::HostField;
using grt::test::HostOperator;

const std::vector<std::pair<int, int>> sizes = {{3, 3}, {4, 5}, {9, 8}, {16, 17}, {41, 62}};

// Coarse-grid geometry from node positions, independently of CoarseAxis: every other fine
// node, the last coarse node on the last fine node; control length = half the distance
// between the neighbouring coarse nodes (one side at a wall).
std::vector<double> coarse_positions(int fine_n, double spacing) {
  std::vector<double> x;
  for (int k = 0; k < fine_n - 1; k += 2) x.push_back(spacing * k);
  if (fine_n % 2 == 0) x.pop_back();  // even: the last interval spans three fine intervals
  x.push_back(spacing * (fine_n - 1));
  return x;
}

double control_length(const std::vector<double>& x, int I) {
  const int n = int(x.size());
  return 0.5 * (x[std::min(I + 1, n - 1)] - x[std::max(I - 1, 0)]);
}

HostOperator with_fixed_walls(HostOperator op) {  // left and bottom walls open
  op.fixed.assign(std::size_t(op.nx) * op.ny, 0);
  for (int j = 0; j < op.ny; ++j)
    for (int i = 0; i < op.nx; ++i) op.fixed[std::size_t(j) * op.nx + i] = i == 0 || j == 0;
  return op;
}

/// Column b of Pᵀ A P, from the transfer and apply kernels on a unit vector.
template <class Space>
HostField galerkin_column(const HostOperator& fine, int coarse_nx, int coarse_ny, int b) {
  HostField unit(coarse_nx, coarse_ny);
  unit.values[b] = 1.0;
  const auto prolongated = grt::test::operator_transfer_on<Space>(fine, unit, false);
  return grt::test::operator_transfer_on<Space>(fine, grt::test::apply_on<Space>(fine, prolongated), true);
}

}  // namespace

TEST(CoarseAxis, CountsAndIntervalsForEverySize) {
  for (int n = 3; n <= 12; ++n) {
    const auto a = CoarseAxis::for_fine(n);
    EXPECT_EQ(a.coarse_n, (n + 1) / 2);
    EXPECT_EQ(a.fine_of(0), 0);
    EXPECT_EQ(a.fine_of(a.coarse_n - 1), n - 1) << n;  // walls map to walls
    for (int c = 1; c < a.coarse_n; ++c) {
      const int length = a.fine_of(c) - a.fine_of(c - 1);
      EXPECT_EQ(length, (n % 2 == 0 && c == a.coarse_n - 1) ? 3 : 2) << n;  // even n: one 3-interval
    }
    for (int k = 0; k < n; ++k) {
      EXPECT_LE(a.fine_of(a.lower_of(k)), k);
      EXPECT_GE(a.fine_of(a.upper_of(k)), k);
      EXPECT_GE(a.linear_upper_weight(k), 0.0);
      EXPECT_LE(a.linear_upper_weight(k), 1.0);
    }
  }
  for (int n = 1; n <= 2; ++n) {  // too short to coarsen: the identity
    EXPECT_FALSE(CoarseAxis::coarsens(n));
    EXPECT_EQ(CoarseAxis::for_fine(n).coarse_n, n);
  }
  EXPECT_TRUE(CoarseAxis::coarsens(3));
}

template <class Space>
class StencilTransfer : public ::testing::Test {};
TYPED_TEST_SUITE(StencilTransfer, grt::test::ExecutionSpaces);

TYPED_TEST(StencilTransfer, BilinearProlongationReproducesLinearFunctions) {
  for (const auto& [nx, ny] : std::vector<std::pair<int, int>>{{3, 3}, {4, 5}, {9, 8}, {16, 17}, {2, 7}}) {
    const auto ax = CoarseAxis::for_fine(nx), ay = CoarseAxis::for_fine(ny);
    HostField coarse(ax.coarse_n, ay.coarse_n), expected(nx, ny);
    for (int J = 0; J < ay.coarse_n; ++J)
      for (int I = 0; I < ax.coarse_n; ++I) coarse(J, I) = 7.0 + 3.0 * ax.fine_of(I) - 5.0 * ay.fine_of(J);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) expected(j, i) = 7.0 + 3.0 * i - 5.0 * j;
    // Thirds (even sizes) round: a few ε of the largest value, ~100.
    EXPECT_LE(grt::test::max_difference(grt::test::prolongate_on<TypeParam>(coarse, nx, ny), expected), 1e-12)
        << nx << "x" << ny;
    const auto ones = grt::test::prolongate_on<TypeParam>(HostField(ax.coarse_n, ay.coarse_n, 1.0), nx, ny);
    EXPECT_LE(grt::test::max_difference(ones, HostField(nx, ny, 1.0)), 1e-15);
    HostField doubled = expected;
    for (auto& v : doubled.values) v *= 2.0;
    EXPECT_LE(grt::test::max_difference(grt::test::prolongate_on<TypeParam>(coarse, nx, ny, expected), doubled),
              1e-12);  // the add mode
  }
}

TYPED_TEST(StencilTransfer, FullWeightingIsTheTransposeOfBilinearProlongation) {
  for (const auto& [nx, ny] : sizes) {
    const auto ax = CoarseAxis::for_fine(nx), ay = CoarseAxis::for_fine(ny);
    const auto r = grt::test::random_field(nx, ny, -1.0, 1.0, 53 + nx);
    const auto e = grt::test::random_field(ax.coarse_n, ay.coarse_n, -1.0, 1.0, 59 + ny);
    EXPECT_NEAR(grt::test::host_dot(grt::test::restrict_on<TypeParam>(r), e),
                grt::test::host_dot(r, grt::test::prolongate_on<TypeParam>(e, nx, ny)), 1e-13 * double(nx * ny))
        << nx << "x" << ny;
  }
}

TYPED_TEST(StencilTransfer, RestrictedControlAreasAreTheCoarseControlAreas) {
  // So the point-value full weighting diag(A_c)⁻¹ Pᵀ diag(A_f) preserves constants on any grid.
  for (const auto& [nx, ny] : std::vector<std::pair<int, int>>{{3, 3}, {4, 5}, {9, 8}, {16, 17}, {161, 246}}) {
    const grt::NodeGrid grid{nx, ny, 0.35e-3, 0.37e-3};
    HostField area(nx, ny);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) area(j, i) = grid.control_area_m2(i, j);
    const auto restricted = grt::test::restrict_on<TypeParam>(area);
    const auto xc = coarse_positions(nx, grid.dx_m), yc = coarse_positions(ny, grid.dy_m);
    HostField expected(int(xc.size()), int(yc.size()));
    for (int J = 0; J < expected.ny; ++J)
      for (int I = 0; I < expected.nx; ++I) expected(J, I) = control_length(xc, I) * control_length(yc, J);
    // The reference differences positions of up to ~250 spacings: ~250 ε of rounding.
    EXPECT_LE(grt::test::relative_difference(restricted, expected), 1e-13) << nx << "x" << ny;
    HostField constant = area;
    for (auto& v : constant.values) v *= 4.25;
    const auto fw = grt::test::restrict_on<TypeParam>(constant);
    for (std::size_t k = 0; k < fw.values.size(); ++k) EXPECT_NEAR(fw.values[k] / restricted.values[k], 4.25, 1e-14);
  }
}

TYPED_TEST(StencilTransfer, OperatorTransferKeepsTheFluxContinuousAndIsAdjoint) {
  for (const bool nine : {false, true})
    for (const auto& [nx, ny] : std::vector<std::pair<int, int>>{{9, 7}, {16, 17}, {40, 33}}) {
      const auto op = grt::test::random_operator(nx, ny, 3.0, 107 + nx, nine);
      const auto ax = CoarseAxis::for_fine(nx), ay = CoarseAxis::for_fine(ny);
      // Constants are preserved (the weights sum to 1).
      const auto ones = grt::test::operator_transfer_on<TypeParam>(op, HostField(ax.coarse_n, ay.coarse_n, 1.0), false);
      EXPECT_LE(grt::test::max_difference(ones, HostField(nx, ny, 1.0)), 1e-14);
      // On a coarse row of a five-point operator the interpolant has equal fluxes through the
      // faces on either side of each interpolated node: T_w (e − e_w) = T_e (e_e − e).
      const auto e = grt::test::operator_transfer_on<TypeParam>(
          op, grt::test::random_field(ax.coarse_n, ay.coarse_n, -1, 1, 5), false);
      const int j = ay.fine_of(1);
      for (int i = 1; i < ax.fine_of(ax.coarse_n - 1) && !nine; ++i) {
        if (i == ax.fine_of(ax.lower_of(i))) continue;  // a coarse node
        const double west = op.face_x(j, i) * (e(j, i) - e(j, i - 1));
        const double east = op.face_x(j, i + 1) * (e(j, i + 1) - e(j, i));
        EXPECT_NEAR(west, east, 1e-12 * (std::abs(west) + std::abs(east)) + 1e-14) << nx << "x" << ny << " at " << i;
      }
      // The restriction is its exact transpose.
      const auto r = grt::test::random_field(nx, ny, -1.0, 1.0, 109);
      const auto ec = grt::test::random_field(ax.coarse_n, ay.coarse_n, -1.0, 1.0, 113);
      EXPECT_NEAR(grt::test::host_dot(grt::test::operator_transfer_on<TypeParam>(op, r, true), ec),
                  grt::test::host_dot(r, grt::test::operator_transfer_on<TypeParam>(op, ec, false)),
                  1e-13 * double(nx * ny));
    }
}

TYPED_TEST(StencilTransfer, CoarseOperatorIsTheGalerkinProduct) {
  struct Case {
    HostOperator fine;
    const char* what;
  };
  const std::vector<Case> cases = {
      {grt::test::random_operator(9, 7, 4.0, 131), "five-point 9x7"},
      {grt::test::random_operator(12, 10, 4.0, 137), "five-point 12x10 (even)"},
      {grt::test::random_operator(11, 8, 3.0, 139, true), "nine-point 11x8"},
      {with_fixed_walls(grt::test::random_operator(10, 9, 4.0, 149)), "five-point 10x9, fixed walls"},
      {with_fixed_walls(grt::test::random_operator(9, 10, 3.0, 151, true)), "nine-point 9x10, fixed walls"}};
  for (const auto& c : cases) {
    const auto coarse = grt::test::coarsen_on<TypeParam>(c.fine);
    const int n = coarse.nx * coarse.ny;
    for (int b = 0; b < n; ++b) {
      if (coarse.is_fixed(b / coarse.nx, b % coarse.nx)) continue;  // corrections vanish there
      const auto expected = galerkin_column<TypeParam>(c.fine, coarse.nx, coarse.ny, b);
      HostField unit(coarse.nx, coarse.ny);
      unit.values[b] = 1.0;
      const auto got = grt::test::apply_on<TypeParam>(coarse, unit);
      const double scale = grt::test::max_abs(expected);
      for (int a = 0; a < n; ++a) {
        if (coarse.is_fixed(a / coarse.nx, a % coarse.nx)) continue;  // decoupled rows
        EXPECT_NEAR(got.values[a], expected.values[a], 1e-12 * scale) << c.what << ": entry " << a << "," << b;
      }
    }
  }
}

TYPED_TEST(StencilTransfer, LayeredMediumKeepsItsSeriesConductance) {
  // Conductivity k_i varying along x by up to 10⁴ between neighbours, random y-faces, no
  // storage: everything coupling coarse column I−1 to I must carry exactly L / Σ (dx / k),
  // the series conductance of the fine path times the total face length L.
  const int nx = 17, ny = 11;
  std::vector<double> k(nx + 1);
  for (int i = 0; i <= nx; ++i) k[i] = (i % 3 == 0) ? 1e-4 : 1.0 + 0.1 * i;
  auto fine = grt::test::random_operator(nx, ny, 2.0, 157);
  fine.storage = HostField(nx, ny);
  double length = 0.0;
  for (int j = 0; j < ny; ++j) {
    const double l = (j == 0 || j == ny - 1) ? 0.5 : 1.0;
    length += l;
    for (int i = 1; i < nx; ++i) fine.face_x(j, i) = k[i] * l;
  }
  const auto coarse = grt::test::coarsen_on<TypeParam>(fine);
  const auto ax = CoarseAxis::for_fine(nx);
  for (int I = 1; I < coarse.nx; ++I) {
    double resistance = 0.0, carried = 0.0;
    for (int f = ax.fine_of(I - 1) + 1; f <= ax.fine_of(I); ++f) resistance += 1.0 / k[f];
    for (int J = 0; J < coarse.ny; ++J) carried += coarse.face_x(J, I);
    for (int J = 1; J < coarse.ny; ++J) carried += coarse.rising(J, I) + coarse.falling(J, I);
    EXPECT_NEAR(carried, length / resistance, 1e-12 * carried) << "coarse interval " << I;
  }
}

namespace {

// Every kernel of kernels/stencil_transfer.hpp once on one backend, results concatenated.
template <class Space>
std::vector<double> all_transfers_on(const HostOperator& op, const HostField& x) {
  std::vector<double> out;
  auto append = [&](const HostField& f) { out.insert(out.end(), f.values.begin(), f.values.end()); };
  const auto ax = CoarseAxis::for_fine(op.nx), ay = CoarseAxis::for_fine(op.ny);
  const auto xc = grt::test::random_field(ax.coarse_n, ay.coarse_n, -1.0, 1.0, 89);
  append(grt::test::restrict_on<Space>(x));
  append(grt::test::prolongate_on<Space>(xc, op.nx, op.ny, x));
  append(grt::test::operator_transfer_on<Space>(op, x, true));
  append(grt::test::operator_transfer_on<Space>(op, xc, false));
  const auto coarse = grt::test::coarsen_on<Space>(op);
  for (const auto* f : {&coarse.storage, &coarse.face_x, &coarse.face_y, &coarse.rising, &coarse.falling}) append(*f);
  return out;
}

}  // namespace

TEST(StencilTransferDeterminism, SerialAndDefaultSpaceAgreeBitwise) {
  for (const bool nine : {false, true}) {
    const auto op = with_fixed_walls(grt::test::random_operator(161, 246, 6.0, 163, nine));
    const auto x = grt::test::random_field(161, 246, -1, 1, 167);
    EXPECT_EQ(all_transfers_on<grt::test::SerialSpace>(op, x), all_transfers_on<grt::test::DefaultSpace>(op, x));
  }
}
