// Stencil kernels of the pressure operator against serial references written here: apply,
// residual, Jacobi and Gauss–Seidel (red–black, four colours) on random five- and nine-point
// operators with 10⁶ coefficient jumps, fixed (Dirichlet) nodes, deterministic dot products;
// bitwise Serial vs the default space. Grid transfer and Galerkin coarsening: test_stencil_transfer.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "backends.hpp"
#include "kernels/stencil.hpp"
#include "kernels/stencil_team.hpp"
#include "stencil_runs.hpp"

namespace {

using grt::test::HostField;
using grt::test::HostOperator;

const std::vector<std::pair<int, int>> sizes = {{1, 4}, {2, 2}, {3, 5}, {8, 7}, {17, 12}, {40, 33}};

// ---- serial references, with explicit branches at the walls ----

/// Σ conductance · x_nb over the neighbours of (j, i), and the diagonal storage + Σ conductance.
double neighbour_sum(const HostOperator& op, const HostField& x, int j, int i, double& diagonal) {
  double s = 0.0;
  diagonal = op.storage(j, i);
  auto add = [&](double t, int jn, int in) { s += t * x(jn, in), diagonal += t; };
  if (i > 0) add(op.face_x(j, i), j, i - 1);
  if (i + 1 < op.nx) add(op.face_x(j, i + 1), j, i + 1);
  if (j > 0) add(op.face_y(j, i), j - 1, i);
  if (j + 1 < op.ny) add(op.face_y(j + 1, i), j + 1, i);
  if (!op.nine_point()) return s;
  if (i > 0 && j > 0) add(op.rising(j, i), j - 1, i - 1);
  if (i + 1 < op.nx && j + 1 < op.ny) add(op.rising(j + 1, i + 1), j + 1, i + 1);
  if (i + 1 < op.nx && j > 0) add(op.falling(j, i + 1), j - 1, i + 1);
  if (i > 0 && j + 1 < op.ny) add(op.falling(j + 1, i), j + 1, i - 1);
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

// Lexicographic Gauss–Seidel over the nodes of each colour in turn.
HostField reference_gauss_seidel(const HostOperator& op, const HostField& b, HostField x) {
  const int colours = op.nine_point() ? 4 : 2;
  auto colour_of = [&](int j, int i) { return op.nine_point() ? (i % 2) + 2 * (j % 2) : (i + j) % 2; };
  for (int colour = 0; colour < colours; ++colour)
    for (int j = 0; j < op.ny; ++j)
      for (int i = 0; i < op.nx; ++i) {
        if (colour_of(j, i) != colour) continue;
        double diagonal;
        const double off = neighbour_sum(op, x, j, i, diagonal);
        x(j, i) = (b(j, i) + off) / diagonal;
      }
  return x;
}

HostOperator with_fixed_walls(HostOperator op, bool left, bool bottom) {
  op.fixed.assign(std::size_t(op.nx) * op.ny, 0);
  for (int j = 0; j < op.ny; ++j)
    for (int i = 0; i < op.nx; ++i) op.fixed[std::size_t(j) * op.nx + i] = (left && i == 0) || (bottom && j == 0);
  return op;
}

}  // namespace

template <class Space>
class Stencil : public ::testing::Test {};
TYPED_TEST_SUITE(Stencil, grt::test::ExecutionSpaces);

TYPED_TEST(Stencil, ApplyAndResidualMatchReference) {
  for (const bool nine : {false, true})
    for (const auto& [nx, ny] : sizes) {
      const auto op = grt::test::random_operator(nx, ny, 6.0, 3 + nx, nine);
      const auto x = grt::test::random_field(nx, ny, -1.0, 1.0, 5 + ny);
      const auto b = grt::test::random_field(nx, ny, -1.0, 1.0, 7 + ny);
      const auto expected = reference_apply(op, x);
      // Rounding: terms up to 1e6 · |x| cancel, so compare against that scale.
      EXPECT_LE(grt::test::max_difference(grt::test::apply_on<TypeParam>(op, x), expected), 1e-9) << nx << "x" << ny;
      HostField expected_r(nx, ny);
      for (std::size_t k = 0; k < b.values.size(); ++k) expected_r.values[k] = b.values[k] - expected.values[k];
      EXPECT_LE(grt::test::max_difference(grt::test::residual_on<TypeParam>(op, b, x), expected_r), 1e-9);
    }
}

TYPED_TEST(Stencil, OperatorIsSymmetricPositiveWithZeroFluxWalls) {
  for (const bool nine : {false, true}) {
    const auto op = grt::test::random_operator(23, 18, 3.0, 11, nine);
    const auto x = grt::test::random_field(23, 18, -1.0, 1.0, 12), y = grt::test::random_field(23, 18, -1.0, 1.0, 13);
    using grt::test::apply_on;
    using grt::test::host_dot;
    const double xay = host_dot(x, apply_on<TypeParam>(op, y)), yax = host_dot(y, apply_on<TypeParam>(op, x));
    EXPECT_NEAR(xay, yax, 1e-12 * std::abs(xay));
    EXPECT_GT(host_dot(x, apply_on<TypeParam>(op, x)), 0.0);
    // A constant sees only the storage: no flux through any coupling, the walls included.
    auto scaled = op.storage;
    for (auto& v : scaled.values) v *= 2.5;
    EXPECT_EQ(apply_on<TypeParam>(op, HostField(23, 18, 2.5)).values, scaled.values);
  }
}

TYPED_TEST(Stencil, JacobiSweepMatchesReference) {
  for (const bool nine : {false, true})
    for (const auto& [nx, ny] : sizes) {
      const auto op = grt::test::random_operator(nx, ny, 6.0, 17 + nx, nine);
      const auto x = grt::test::random_field(nx, ny, -1, 1, 19), b = grt::test::random_field(nx, ny, -1, 1, 23);
      for (const double weight : {1.0, 0.8})
        EXPECT_LE(grt::test::relative_difference(grt::test::jacobi_on<TypeParam>(op, b, x, weight),
                                                 reference_jacobi(op, b, x, weight)),
                  1e-13);
    }
}

TYPED_TEST(Stencil, GaussSeidelSweepMatchesLexicographicReference) {
  for (const bool nine : {false, true})
    for (const auto& [nx, ny] : sizes) {
      const auto op = grt::test::random_operator(nx, ny, 6.0, 29 + nx, nine);
      const auto x = grt::test::random_field(nx, ny, -1, 1, 31), b = grt::test::random_field(nx, ny, -1, 1, 37);
      // Same arithmetic, and nodes of one colour are independent: equal up to the order of
      // the neighbour sum, i.e. to a few rounding errors.
      EXPECT_LE(grt::test::relative_difference(grt::test::gauss_seidel_on<TypeParam>(op, b, x, 1),
                                               reference_gauss_seidel(op, b, x)),
                1e-14)
          << nx << "x" << ny << (nine ? " nine-point" : "");
    }
}

TYPED_TEST(Stencil, GaussSeidelSweepsInOneRegionAreTheSweepsOneByOneBitForBit) {
  // Multigrid's smoother: on host spaces one parallel region for all its sweeps. Nodes of one
  // colour are independent, so the same updates in the same colour order give the same bits.
  using Mem = typename TypeParam::memory_space;
  for (const bool nine : {false, true})
    for (const bool reversed : {false, true})
      for (const auto& [nx, ny] : sizes) {
        const auto op = grt::test::operator_to_device<Mem>(
            with_fixed_walls(grt::test::random_operator(nx, ny, 6.0, 53 + nx, nine), true, false));
        const auto b = grt::test::to_device<double, Mem>(grt::test::random_field(nx, ny, -1, 1, 59));
        const auto start = grt::test::random_field(nx, ny, -1, 1, 61);
        auto one_by_one = grt::test::to_device<double, Mem>(start),
             in_one_region = grt::test::to_device<double, Mem>(start);
        for (int s = 0; s < 3; ++s) grt::gauss_seidel_sweep<TypeParam>(op, b, one_by_one, reversed);
        grt::gauss_seidel_sweeps<TypeParam>(op, b, in_one_region, 3, reversed);
        EXPECT_EQ(grt::test::to_host(in_one_region).values, grt::test::to_host(one_by_one).values)
            << nx << "x" << ny << (nine ? " nine-point" : "") << (reversed ? " reversed" : "");
      }
}

TYPED_TEST(Stencil, GaussSeidelConvergesToTheSolution) {
  // Diagonally dominant SPD: Gauss–Seidel converges; its fixed point solves A x = b.
  for (const bool nine : {false, true}) {
    const auto op = grt::test::random_operator(12, 9, 1.0, 41, nine);
    const auto b = grt::test::random_field(12, 9, -1.0, 1.0, 43);
    const auto x = grt::test::gauss_seidel_on<TypeParam>(op, b, HostField(12, 9), 2000);
    EXPECT_LE(grt::test::max_abs(grt::test::residual_on<TypeParam>(op, b, x)), 1e-12 * grt::test::max_abs(b));
  }
}

TYPED_TEST(Stencil, FixedNodesAreDirichletRows) {
  for (const bool nine : {false, true}) {
    const auto op = with_fixed_walls(grt::test::random_operator(14, 11, 4.0, 67, nine), true, true);
    auto unmasked = op;
    unmasked.fixed.clear();
    auto zero_at_fixed = [&](HostField f) {
      for (int k = 0; k < 14 * 11; ++k)
        if (op.fixed[k]) f.values[k] = 0.0;
      return f;
    };
    const auto x = zero_at_fixed(grt::test::random_field(14, 11, -1.0, 1.0, 71));
    const auto y = zero_at_fixed(grt::test::random_field(14, 11, -1.0, 1.0, 72));
    // On vectors vanishing at fixed nodes: free rows as without the mask, fixed rows 0, and
    // the operator is symmetric there.
    const auto expected = reference_apply(unmasked, x), got = grt::test::apply_on<TypeParam>(op, x);
    for (int j = 0; j < 11; ++j)
      for (int i = 0; i < 14; ++i) EXPECT_NEAR(got(j, i), op.is_fixed(j, i) ? 0.0 : expected(j, i), 1e-10);
    using grt::test::host_dot;
    const double xay = host_dot(x, grt::test::apply_on<TypeParam>(op, y));
    EXPECT_NEAR(xay, host_dot(y, got), 1e-12 * std::abs(xay));
    // Gauss–Seidel with b = 0 at fixed nodes puts them at exactly 0, from any guess.
    const auto b = zero_at_fixed(grt::test::random_field(14, 11, -1.0, 1.0, 73));
    const auto swept = grt::test::gauss_seidel_on<TypeParam>(op, b, grt::test::random_field(14, 11, -1, 1, 74), 1);
    for (int k = 0; k < 14 * 11; ++k)
      if (op.fixed[k]) {
        EXPECT_EQ(swept.values[k], 0.0);
      }
    const auto jacobi = grt::test::jacobi_on<TypeParam>(op, b, grt::test::random_field(14, 11, -1, 1, 75), 1.0);
    for (int k = 0; k < 14 * 11; ++k)
      if (op.fixed[k]) {
        EXPECT_EQ(jacobi.values[k], 0.0);
      }
  }
}

TYPED_TEST(Stencil, DotProductMatchesSerialSum) {
  for (const auto& [nx, ny] : std::vector<std::pair<int, int>>{{1, 1}, {33, 40}, {161, 246}}) {
    const auto a = grt::test::random_field(nx, ny, -1.0, 1.0, 79), b = grt::test::random_field(nx, ny, -1.0, 1.0, 83);
    EXPECT_NEAR(grt::test::dot_on<TypeParam>(a, b), grt::test::host_dot(a, b), 1e-13 * double(nx * ny));
  }
}

namespace {

// Every kernel of kernels/stencil.hpp once on one backend, results concatenated.
template <class Space>
std::vector<double> all_kernels_on(const HostOperator& op, const HostField& b, const HostField& x) {
  std::vector<double> out;
  auto append = [&](const HostField& f) { out.insert(out.end(), f.values.begin(), f.values.end()); };
  append(grt::test::apply_on<Space>(op, x));
  append(grt::test::residual_on<Space>(op, b, x));
  append(grt::test::jacobi_on<Space>(op, b, x, 0.8));
  append(grt::test::gauss_seidel_on<Space>(op, b, x, 3));
  out.push_back(grt::test::dot_on<Space>(x, b));
  return out;
}

}  // namespace

TEST(StencilDeterminism, SerialAndDefaultSpaceAgreeBitwise) {
  for (const bool nine : {false, true}) {
    const auto op = with_fixed_walls(grt::test::random_operator(161, 246, 6.0, 97, nine), false, true);
    const auto b = grt::test::random_field(161, 246, -1, 1, 101), x = grt::test::random_field(161, 246, -1, 1, 103);
    EXPECT_EQ(all_kernels_on<grt::test::SerialSpace>(op, b, x), all_kernels_on<grt::test::DefaultSpace>(op, b, x));
  }
}
