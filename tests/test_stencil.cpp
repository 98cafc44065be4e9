// Stencil kernels of the pressure operator against serial references written here: apply,
// residual, Jacobi and red–black Gauss–Seidel on random operators with 10⁶ coefficient
// jumps, fixed-node elimination, grid transfer on odd and even sizes, operator coarsening
// against geometry, deterministic dot products; bitwise Serial vs the default space.

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "backends.hpp"
#include "kernels/stencil.hpp"
#include "node_fields.hpp"

namespace {

using grt::CoarseAxis;
using grt::test::HostField;
using grt::test::HostOperator;

const std::vector<std::pair<int, int>> sizes = {{1, 4}, {2, 2}, {3, 5}, {8, 7}, {17, 12}, {40, 33}};

// ---- serial references, with explicit branches at the walls ----

double neighbour_sum(const HostOperator& op, const HostField& x, int j, int i, double& diagonal) {
  double s = 0.0;
  diagonal = op.storage(j, i);
  if (i > 0) s += op.face_x(j, i) * x(j, i - 1), diagonal += op.face_x(j, i);
  if (i + 1 < op.nx) s += op.face_x(j, i + 1) * x(j, i + 1), diagonal += op.face_x(j, i + 1);
  if (j > 0) s += op.face_y(j, i) * x(j - 1, i), diagonal += op.face_y(j, i);
  if (j + 1 < op.ny) s += op.face_y(j + 1, i) * x(j + 1, i), diagonal += op.face_y(j + 1, i);
  return s;
}

HostField reference_apply(const HostOperator& op, const HostField& x) {
  HostField y(op.nx, op.ny);
  for (int j = 0; j < op.ny; ++j)
    for (int i = 0; i < op.nx; ++i) {
      double diagonal;
      const double off = neighbour_sum(op, x, j, i, diagonal);
      y(j, i) = diagonal * x(j, i) - off;
    }
  return y;
}

HostField reference_jacobi(const HostOperator& op, const HostField& b, const HostField& x, double weight) {
  HostField y(op.nx, op.ny);
  for (int j = 0; j < op.ny; ++j)
    for (int i = 0; i < op.nx; ++i) {
      double diagonal;
      const double off = neighbour_sum(op, x, j, i, diagonal);
      y(j, i) = x(j, i) + weight * ((b(j, i) + off) / diagonal - x(j, i));
    }
  return y;
}

// Lexicographic Gauss–Seidel over the red nodes, then over the black ones.
HostField reference_red_black(const HostOperator& op, const HostField& b, HostField x) {
  for (int colour = 0; colour < 2; ++colour)
    for (int j = 0; j < op.ny; ++j)
      for (int i = 0; i < op.nx; ++i) {
        if ((i + j) % 2 != colour) continue;
        double diagonal;
        const double off = neighbour_sum(op, x, j, i, diagonal);
        x(j, i) = (b(j, i) + off) / diagonal;
      }
  return x;
}

double host_dot(const HostField& a, const HostField& b) {
  double s = 0.0;
  for (std::size_t k = 0; k < a.values.size(); ++k) s += a.values[k] * b.values[k];
  return s;
}

double relative_difference(const HostField& a, const HostField& b) {
  return grt::test::max_difference(a, b) / std::max(grt::test::max_abs(b), 1e-300);
}

// ---- the kernels, run on one backend ----

template <class Space>
using Field = grt::NodeFieldDouble<typename Space::memory_space>;

template <class Space>
HostField apply_on(const HostOperator& h, const HostField& x) {
  using Mem = typename Space::memory_space;
  const auto op = grt::test::operator_to_device<Mem>(h);
  Field<Space> y("y", h.ny, h.nx);
  grt::apply_operator<Space>(op, grt::test::to_device<double, Mem>(x), y);
  return grt::test::to_host(y);
}

template <class Space>
HostField residual_on(const HostOperator& h, const HostField& b, const HostField& x) {
  using Mem = typename Space::memory_space;
  Field<Space> r("r", h.ny, h.nx);
  grt::compute_residual<Space>(grt::test::operator_to_device<Mem>(h), grt::test::to_device<double, Mem>(b),
                               grt::test::to_device<double, Mem>(x), r);
  return grt::test::to_host(r);
}

template <class Space>
HostField jacobi_on(const HostOperator& h, const HostField& b, const HostField& x, double weight) {
  using Mem = typename Space::memory_space;
  Field<Space> y("y", h.ny, h.nx);
  grt::jacobi_sweep<Space>(grt::test::operator_to_device<Mem>(h), grt::test::to_device<double, Mem>(b),
                           grt::test::to_device<double, Mem>(x), y, weight);
  return grt::test::to_host(y);
}

template <class Space>
HostField red_black_on(const HostOperator& h, const HostField& b, const HostField& x, int sweeps) {
  using Mem = typename Space::memory_space;
  const auto op = grt::test::operator_to_device<Mem>(h);
  const auto bd = grt::test::to_device<double, Mem>(b);
  auto xd = grt::test::to_device<double, Mem>(x);
  for (int s = 0; s < sweeps; ++s) grt::red_black_sweep<Space>(op, bd, xd);
  return grt::test::to_host(xd);
}

template <class Space>
HostField restrict_on(const HostField& fine) {
  using Mem = typename Space::memory_space;
  Field<Space> coarse("coarse", CoarseAxis::for_fine(fine.ny).coarse_n, CoarseAxis::for_fine(fine.nx).coarse_n);
  grt::restrict_full_weighting<Space>(grt::test::to_device<double, Mem>(fine), coarse);
  return grt::test::to_host(coarse);
}

template <class Space>
HostField prolongate_on(const HostField& coarse, int fine_nx, int fine_ny, const HostField& add_to = {}) {
  using Mem = typename Space::memory_space;
  Field<Space> fine("fine", fine_ny, fine_nx);
  if (!add_to.values.empty()) Kokkos::deep_copy(fine, grt::test::to_device<double, Mem>(add_to));
  grt::prolongate_bilinear<Space>(grt::test::to_device<double, Mem>(coarse), fine, !add_to.values.empty());
  return grt::test::to_host(fine);
}

template <class Space>
HostOperator coarsen_on(const HostOperator& h) {
  using Mem = typename Space::memory_space;
  const auto fine = grt::test::operator_to_device<Mem>(h);
  const auto coarse = grt::StencilOperator<Mem>::allocate(CoarseAxis::for_fine(h.nx).coarse_n,
                                                          CoarseAxis::for_fine(h.ny).coarse_n, !h.fixed.empty(), "c");
  grt::coarsen_operator<Space>(fine, coarse);
  return grt::test::operator_to_host(coarse);
}

template <class Space>
HostOperator eliminate_on(const HostOperator& h) {
  const auto op = grt::test::operator_to_device<typename Space::memory_space>(h);
  grt::eliminate_fixed_nodes<Space>(op);
  return grt::test::operator_to_host(op);
}

template <class Space>
double dot_on(const HostField& a, const HostField& b) {
  using Mem = typename Space::memory_space;
  return grt::node_dot<Space>(grt::test::to_device<double, Mem>(a), grt::test::to_device<double, Mem>(b));
}

HostOperator with_fixed_walls(HostOperator op, bool left, bool bottom) {
  op.fixed.assign(std::size_t(op.nx) * op.ny, 0);
  for (int j = 0; j < op.ny; ++j)
    for (int i = 0; i < op.nx; ++i) op.fixed[std::size_t(j) * op.nx + i] = (left && i == 0) || (bottom && j == 0);
  return op;
}

// Coarse-grid geometry computed from node positions, independently of CoarseAxis::weight:
// coarse node I at fine index min(2I, n−1); control length = half the distance between the
// neighbouring coarse nodes (one side at a wall).
std::vector<double> coarse_positions(int fine_n, double spacing) {
  std::vector<double> x;
  for (int I = 0; I < fine_n / 2 + 1; ++I) x.push_back(spacing * std::min(2 * I, fine_n - 1));
  return x;
}

double control_length(const std::vector<double>& x, int I) {
  const int n = int(x.size());
  return 0.5 * (x[std::min(I + 1, n - 1)] - x[std::max(I - 1, 0)]);
}

}  // namespace

template <class Space>
class Stencil : public ::testing::Test {};
TYPED_TEST_SUITE(Stencil, grt::test::ExecutionSpaces);

TYPED_TEST(Stencil, ApplyAndResidualMatchReference) {
  for (const auto& [nx, ny] : sizes) {
    const auto op = grt::test::random_operator(nx, ny, 6.0, 3 + nx);
    const auto x = grt::test::random_field(nx, ny, -1.0, 1.0, 5 + ny);
    const auto b = grt::test::random_field(nx, ny, -1.0, 1.0, 7 + ny);
    const auto expected = reference_apply(op, x);
    // Rounding: terms up to 1e6 · |x| cancel, so compare against that scale.
    EXPECT_LE(grt::test::max_difference(apply_on<TypeParam>(op, x), expected), 1e-9) << nx << "x" << ny;
    HostField expected_r(nx, ny);
    for (std::size_t k = 0; k < b.values.size(); ++k) expected_r.values[k] = b.values[k] - expected.values[k];
    EXPECT_LE(grt::test::max_difference(residual_on<TypeParam>(op, b, x), expected_r), 1e-9);
  }
}

TYPED_TEST(Stencil, OperatorIsSymmetricPositiveWithZeroFluxWalls) {
  const auto op = grt::test::random_operator(23, 18, 3.0, 11);
  const auto x = grt::test::random_field(23, 18, -1.0, 1.0, 12), y = grt::test::random_field(23, 18, -1.0, 1.0, 13);
  const double xay = host_dot(x, apply_on<TypeParam>(op, y)), yax = host_dot(y, apply_on<TypeParam>(op, x));
  EXPECT_NEAR(xay, yax, 1e-12 * std::abs(xay));
  EXPECT_GT(host_dot(x, apply_on<TypeParam>(op, x)), 0.0);
  // A constant sees only the storage: no flux through any face, the walls included.
  EXPECT_EQ(apply_on<TypeParam>(op, HostField(23, 18, 2.5)).values,
            [&] {
              auto s = op.storage;
              for (auto& v : s.values) v *= 2.5;
              return s.values;
            }());
}

TYPED_TEST(Stencil, JacobiSweepMatchesReference) {
  for (const auto& [nx, ny] : sizes) {
    const auto op = grt::test::random_operator(nx, ny, 6.0, 17 + nx);
    const auto x = grt::test::random_field(nx, ny, -1.0, 1.0, 19), b = grt::test::random_field(nx, ny, -1.0, 1.0, 23);
    for (const double weight : {1.0, 0.8})
      EXPECT_LE(relative_difference(jacobi_on<TypeParam>(op, b, x, weight), reference_jacobi(op, b, x, weight)),
                1e-13);
  }
}

TYPED_TEST(Stencil, RedBlackSweepMatchesLexicographicReference) {
  for (const auto& [nx, ny] : sizes) {
    const auto op = grt::test::random_operator(nx, ny, 6.0, 29 + nx);
    const auto x = grt::test::random_field(nx, ny, -1.0, 1.0, 31), b = grt::test::random_field(nx, ny, -1.0, 1.0, 37);
    // Same arithmetic, and same-colour nodes are independent: equal up to the order of the
    // neighbour sum, i.e. to a few rounding errors.
    EXPECT_LE(relative_difference(red_black_on<TypeParam>(op, b, x, 1), reference_red_black(op, b, x)), 1e-14)
        << nx << "x" << ny;
  }
}

TYPED_TEST(Stencil, GaussSeidelConvergesToTheSolution) {
  // Diagonally dominant SPD: Gauss–Seidel converges; its fixed point solves A x = b.
  const auto op = grt::test::random_operator(12, 9, 1.0, 41);
  const auto b = grt::test::random_field(12, 9, -1.0, 1.0, 43);
  const auto x = red_black_on<TypeParam>(op, b, HostField(12, 9), 2000);
  EXPECT_LE(grt::test::max_abs(residual_on<TypeParam>(op, b, x)), 1e-12 * grt::test::max_abs(b));
}

TEST(CoarseAxis, CountsAndPartitionOfUnityForEverySize) {
  for (int n = 1; n <= 12; ++n) {
    const auto a = CoarseAxis::for_fine(n);
    EXPECT_EQ(a.coarse_n, n / 2 + 1);
    EXPECT_EQ(a.fine_of(0), 0);
    EXPECT_EQ(a.fine_of(a.coarse_n - 1), n - 1) << n;  // walls map to walls
    for (int k = 0; k < n; ++k) {
      double sum = 0.0;
      for (int c = 0; c < a.coarse_n; ++c) sum += a.weight(k, c);
      EXPECT_EQ(sum, 1.0) << "fine node " << k << " of " << n;
    }
  }
  EXPECT_FALSE(CoarseAxis::coarsens(2));
  EXPECT_TRUE(CoarseAxis::coarsens(3));
}

TYPED_TEST(Stencil, ProlongationReproducesLinearFunctionsExactly) {
  for (const auto& [nx, ny] : std::vector<std::pair<int, int>>{{3, 3}, {4, 5}, {9, 8}, {16, 17}, {2, 7}}) {
    const auto ax = CoarseAxis::for_fine(nx), ay = CoarseAxis::for_fine(ny);
    HostField coarse(ax.coarse_n, ay.coarse_n), expected(nx, ny);
    for (int J = 0; J < ay.coarse_n; ++J)
      for (int I = 0; I < ax.coarse_n; ++I) coarse(J, I) = 7.0 + 3.0 * ax.fine_of(I) - 5.0 * ay.fine_of(J);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) expected(j, i) = 7.0 + 3.0 * i - 5.0 * j;
    // Integers and halves: the interpolation is exact in floating point.
    EXPECT_EQ(prolongate_on<TypeParam>(coarse, nx, ny).values, expected.values) << nx << "x" << ny;
    EXPECT_EQ(prolongate_on<TypeParam>(HostField(ax.coarse_n, ay.coarse_n, 1.0), nx, ny).values,
              HostField(nx, ny, 1.0).values);
    HostField doubled = expected;
    for (auto& v : doubled.values) v *= 2.0;
    EXPECT_EQ(prolongate_on<TypeParam>(coarse, nx, ny, expected).values, doubled.values);  // the add mode
  }
}

TYPED_TEST(Stencil, RestrictionIsTheTransposeOfProlongation) {
  for (const auto& [nx, ny] : std::vector<std::pair<int, int>>{{3, 3}, {4, 5}, {9, 8}, {16, 17}, {41, 62}}) {
    const auto ax = CoarseAxis::for_fine(nx), ay = CoarseAxis::for_fine(ny);
    const auto r = grt::test::random_field(nx, ny, -1.0, 1.0, 53 + nx);
    const auto e = grt::test::random_field(ax.coarse_n, ay.coarse_n, -1.0, 1.0, 59 + ny);
    const double restricted = host_dot(restrict_on<TypeParam>(r), e);
    const double prolongated = host_dot(r, prolongate_on<TypeParam>(e, nx, ny));
    EXPECT_NEAR(restricted, prolongated, 1e-13 * double(nx * ny)) << nx << "x" << ny;
  }
}

TYPED_TEST(Stencil, RestrictedControlAreasAreTheCoarseControlAreas) {
  // So the point-value full weighting diag(A_c)⁻¹ Pᵀ diag(A_f) preserves constants on any grid.
  for (const auto& [nx, ny] : std::vector<std::pair<int, int>>{{3, 3}, {4, 5}, {9, 8}, {16, 17}, {161, 246}}) {
    const grt::NodeGrid grid{nx, ny, 0.35e-3, 0.37e-3};
    HostField area(nx, ny);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) area(j, i) = grid.control_area_m2(i, j);
    const auto restricted = restrict_on<TypeParam>(area);
    const auto xc = coarse_positions(nx, grid.dx_m), yc = coarse_positions(ny, grid.dy_m);
    HostField expected(int(xc.size()), int(yc.size()));
    for (int J = 0; J < expected.ny; ++J)
      for (int I = 0; I < expected.nx; ++I) expected(J, I) = control_length(xc, I) * control_length(yc, J);
    // The reference differences positions of up to ~250 spacings: ~250 ε of rounding.
    EXPECT_LE(relative_difference(restricted, expected), 1e-13) << nx << "x" << ny;
    HostField constant = area;
    for (auto& v : constant.values) v *= 4.25;
    const auto fw = restrict_on<TypeParam>(constant);
    for (std::size_t k = 0; k < fw.values.size(); ++k) EXPECT_NEAR(fw.values[k] / restricted.values[k], 4.25, 1e-14);
  }
}

TYPED_TEST(Stencil, CoarseOperatorOfConstantCoefficientsIsTheCoarseDiscretisation) {
  // K = 1, storage = σ·A on a uniform grid → the five-point discretisation on the (possibly
  // non-uniform) coarse grid: T = (control length across)/(node distance), storage = σ·A_c.
  const double sigma = 3.0;
  for (const auto& [nx, ny] : std::vector<std::pair<int, int>>{{5, 5}, {6, 9}, {16, 17}, {161, 246}}) {
    const grt::NodeGrid grid{nx, ny, 1.0, 1.0};
    HostOperator fine{nx, ny, HostField(nx, ny), HostField(nx + 1, ny), HostField(nx, ny + 1), {}};
    auto half_on_wall = [](int k, int n) { return (k == 0 || k == n - 1) ? 0.5 : 1.0; };
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        fine.storage(j, i) = sigma * grid.control_area_m2(i, j);
        if (i > 0) fine.face_x(j, i) = half_on_wall(j, ny);
        if (j > 0) fine.face_y(j, i) = half_on_wall(i, nx);
      }
    const auto coarse = coarsen_on<TypeParam>(fine);
    const auto xc = coarse_positions(nx, 1.0), yc = coarse_positions(ny, 1.0);
    for (int J = 0; J < coarse.ny; ++J)
      for (int I = 0; I < coarse.nx; ++I) {
        EXPECT_NEAR(coarse.storage(J, I), sigma * control_length(xc, I) * control_length(yc, J), 1e-13);
        const double tx = I > 0 ? control_length(yc, J) / (xc[I] - xc[I - 1]) : 0.0;
        const double ty = J > 0 ? control_length(xc, I) / (yc[J] - yc[J - 1]) : 0.0;
        EXPECT_NEAR(coarse.face_x(J, I), tx, 1e-14) << nx << "x" << ny << " at " << J << "," << I;
        EXPECT_NEAR(coarse.face_y(J, I), ty, 1e-14) << nx << "x" << ny << " at " << J << "," << I;
      }
    EXPECT_EQ(coarse.face_x(0, coarse.nx), 0.0);
    EXPECT_EQ(coarse.face_y(coarse.ny, 0), 0.0);
  }
}

TYPED_TEST(Stencil, CoarseFacesOfALayeredMediumAreItsEffectiveConductance) {
  // Conductivity k_i varying along x by up to 10⁴ between neighbours: a coarse x-face must
  // carry exactly the series conductance L / Σ (dx / k) of the fine path it replaces.
  const int nx = 18, ny = 11;
  std::vector<double> k(nx + 1);
  for (int i = 0; i <= nx; ++i) k[i] = (i % 3 == 0) ? 1e-4 : 1.0 + 0.1 * i;
  HostOperator fine{nx, ny, HostField(nx, ny, 1.0), HostField(nx + 1, ny), HostField(nx, ny + 1), {}};
  for (int j = 0; j < ny; ++j)
    for (int i = 1; i < nx; ++i) fine.face_x(j, i) = k[i] * ((j == 0 || j == ny - 1) ? 0.5 : 1.0);
  const auto coarse = coarsen_on<TypeParam>(fine);
  const auto ax = CoarseAxis::for_fine(nx);
  const auto yc = coarse_positions(ny, 1.0);
  for (int J = 0; J < coarse.ny; ++J)
    for (int I = 1; I < coarse.nx; ++I) {
      double resistance = 0.0;
      for (int f = ax.fine_of(I - 1) + 1; f <= ax.fine_of(I); ++f) resistance += 1.0 / k[f];
      EXPECT_NEAR(coarse.face_x(J, I), control_length(yc, J) / resistance, 1e-12 * coarse.face_x(J, I));
    }
}

TYPED_TEST(Stencil, CoarseOperatorKeepsTheRestrictedRowSums) {
  // A_c·1 = Pᵀ(A·1): the coarse level sees the same storage as the fine one.
  for (const auto& [nx, ny] : std::vector<std::pair<int, int>>{{7, 6}, {40, 33}}) {
    const auto fine = grt::test::random_operator(nx, ny, 3.0, 61 + nx);
    const auto coarse = coarsen_on<TypeParam>(fine);
    const auto expected = restrict_on<TypeParam>(apply_on<TypeParam>(fine, HostField(nx, ny, 1.0)));
    EXPECT_LE(relative_difference(apply_on<TypeParam>(coarse, HostField(coarse.nx, coarse.ny, 1.0)), expected), 1e-14);
  }
}

TYPED_TEST(Stencil, FixedNodesBecomeDecoupledDirichletRows) {
  const auto original = with_fixed_walls(grt::test::random_operator(14, 11, 4.0, 67), true, true);
  const auto eliminated = eliminate_on<TypeParam>(original);
  auto x = grt::test::random_field(14, 11, -1.0, 1.0, 71);
  for (int j = 0; j < 11; ++j)
    for (int i = 0; i < 14; ++i)
      if (original.fixed[std::size_t(j) * 14 + i]) x(j, i) = 0.0;
  // With the boundary value 0 the rows of free nodes are unchanged; fixed rows give 0.
  const auto expected = reference_apply(original, x), got = apply_on<TypeParam>(eliminated, x);
  for (int j = 0; j < 11; ++j)
    for (int i = 0; i < 14; ++i) {
      const bool fixed = original.fixed[std::size_t(j) * 14 + i] != 0;
      EXPECT_NEAR(got(j, i), fixed ? 0.0 : expected(j, i), 1e-10) << j << "," << i;
      if (fixed) {
        EXPECT_GT(eliminated.storage(j, i), 0.0);
        EXPECT_EQ(eliminated.face_x(j, i + 1), 0.0);
        EXPECT_EQ(eliminated.face_y(j + 1, i), 0.0);
      }
    }
  // Gauss–Seidel with b = 0 at fixed nodes keeps them at exactly 0.
  auto b = grt::test::random_field(14, 11, -1.0, 1.0, 73);
  for (int k = 0; k < 14 * 11; ++k)
    if (original.fixed[k]) b.values[k] = 0.0;
  const auto swept = red_black_on<TypeParam>(eliminated, b, HostField(14, 11), 3);
  for (int k = 0; k < 14 * 11; ++k)
    if (original.fixed[k]) {
      EXPECT_EQ(swept.values[k], 0.0);
    }
  // The coarse operator keeps the fixed walls decoupled.
  const auto coarse = coarsen_on<TypeParam>(eliminated);
  for (int J = 0; J < coarse.ny; ++J) {
    EXPECT_EQ(coarse.fixed[std::size_t(J) * coarse.nx], 1);
    EXPECT_EQ(coarse.face_x(J, 1), 0.0);
  }
  for (int I = 0; I < coarse.nx; ++I) EXPECT_EQ(coarse.face_y(1, I), 0.0);
  EXPECT_EQ(coarse.fixed[std::size_t(coarse.nx) + 1], 0);
}

TYPED_TEST(Stencil, DotProductMatchesSerialSum) {
  for (const auto& [nx, ny] : std::vector<std::pair<int, int>>{{1, 1}, {33, 40}, {161, 246}}) {
    const auto a = grt::test::random_field(nx, ny, -1.0, 1.0, 79), b = grt::test::random_field(nx, ny, -1.0, 1.0, 83);
    const double expected = host_dot(a, b);
    EXPECT_NEAR(dot_on<TypeParam>(a, b), expected, 1e-13 * double(nx * ny));
  }
}

namespace {

// Every kernel once on one backend, results concatenated.
template <class Space>
std::vector<double> all_kernels_on(const HostOperator& op, const HostField& b, const HostField& x) {
  std::vector<double> out;
  auto append = [&](const HostField& f) { out.insert(out.end(), f.values.begin(), f.values.end()); };
  append(apply_on<Space>(op, x));
  append(residual_on<Space>(op, b, x));
  append(jacobi_on<Space>(op, b, x, 0.8));
  append(red_black_on<Space>(op, b, x, 3));
  append(restrict_on<Space>(x));
  const auto ax = CoarseAxis::for_fine(op.nx), ay = CoarseAxis::for_fine(op.ny);
  append(prolongate_on<Space>(grt::test::random_field(ax.coarse_n, ay.coarse_n, -1.0, 1.0, 89), op.nx, op.ny, x));
  const auto coarse = coarsen_on<Space>(eliminate_on<Space>(op));
  append(coarse.storage);
  append(coarse.face_x);
  append(coarse.face_y);
  out.push_back(dot_on<Space>(x, b));
  return out;
}

}  // namespace

TEST(StencilDeterminism, SerialAndDefaultSpaceAgreeBitwise) {
  const auto op = with_fixed_walls(grt::test::random_operator(161, 246, 6.0, 97), false, true);
  const auto b = grt::test::random_field(161, 246, -1.0, 1.0, 101), x = grt::test::random_field(161, 246, -1, 1, 103);
  EXPECT_EQ(all_kernels_on<grt::test::SerialSpace>(op, b, x), all_kernels_on<grt::test::DefaultSpace>(op, b, x));
}
