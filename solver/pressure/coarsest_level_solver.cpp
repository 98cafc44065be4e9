#include "solver/pressure/coarsest_level_solver.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <vector>

namespace grt {

struct CoarsestLevelSolver::Factorisation {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  int nodes = 0;
};

CoarsestLevelSolver::CoarsestLevelSolver() = default;
CoarsestLevelSolver::~CoarsestLevelSolver() = default;
CoarsestLevelSolver::CoarsestLevelSolver(CoarsestLevelSolver&&) noexcept = default;
CoarsestLevelSolver& CoarsestLevelSolver::operator=(CoarsestLevelSolver&&) noexcept = default;

bool CoarsestLevelSolver::factorise(const HostOperator& op) {
  const int nx = op.nx, ny = op.ny;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(std::size_t(9) * nx * ny);
  auto node = [nx](int j, int i) { return j * nx + i; };
  // Face and corner arrays have one more column than nodes.
  auto face_x = [&](int j, int i) { return op.face_x[j * (nx + 1) + i]; };
  auto face_y = [&](int j, int i) { return op.face_y[j * nx + i]; };
  auto rising = [&](int j, int i) { return op.rising[j * (nx + 1) + i]; };
  auto falling = [&](int j, int i) { return op.falling[j * (nx + 1) + i]; };
  auto fixed = [&](int j, int i) { return op.fixed != nullptr && op.fixed[node(j, i)] != 0; };
  // Couples (j, i) with (jn, in) by conductance t: +t on the diagonal, −t off it unless the
  // neighbour is fixed (its value 0 is eliminated).
  auto couple = [&](int j, int i, int jn, int in, double t) {
    entries.emplace_back(node(j, i), node(j, i), t);
    if (!fixed(jn, in)) entries.emplace_back(node(j, i), node(jn, in), -t);
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      entries.emplace_back(node(j, i), node(j, i), op.storage[node(j, i)]);
      if (fixed(j, i)) continue;
      if (i > 0) couple(j, i, j, i - 1, face_x(j, i));
      if (i + 1 < nx) couple(j, i, j, i + 1, face_x(j, i + 1));
      if (j > 0) couple(j, i, j - 1, i, face_y(j, i));
      if (j + 1 < ny) couple(j, i, j + 1, i, face_y(j + 1, i));
      if (op.rising == nullptr) continue;
      if (i > 0 && j > 0) couple(j, i, j - 1, i - 1, rising(j, i));
      if (i + 1 < nx && j + 1 < ny) couple(j, i, j + 1, i + 1, rising(j + 1, i + 1));
      if (i + 1 < nx && j > 0) couple(j, i, j - 1, i + 1, falling(j, i + 1));
      if (i > 0 && j + 1 < ny) couple(j, i, j + 1, i - 1, falling(j + 1, i));
    }
  Eigen::SparseMatrix<double> matrix(nx * ny, nx * ny);
  matrix.setFromTriplets(entries.begin(), entries.end());
  if (!factorisation_) factorisation_ = std::make_unique<Factorisation>();
  factorisation_->nodes = nx * ny;
  factorisation_->ldlt.compute(matrix);
  if (factorisation_->ldlt.info() != Eigen::Success) return false;
  return (factorisation_->ldlt.vectorD().array() > 0.0).all();
}

void CoarsestLevelSolver::solve(const double* b, double* x) const {
  const int n = factorisation_->nodes;
  Eigen::Map<Eigen::VectorXd>(x, n) = factorisation_->ldlt.solve(Eigen::Map<const Eigen::VectorXd>(b, n));
}

CoarsestLevelSolver::Factor CoarsestLevelSolver::factor() const {
  const auto& ldlt = factorisation_->ldlt;
  Eigen::SparseMatrix<double> lower = ldlt.matrixL().nestedExpression();
  lower.makeCompressed();
  const int n = factorisation_->nodes;
  Factor f;
  f.n = n;
  f.column_starts.assign(lower.outerIndexPtr(), lower.outerIndexPtr() + n + 1);
  f.rows.assign(lower.innerIndexPtr(), lower.innerIndexPtr() + lower.nonZeros());
  f.values.assign(lower.valuePtr(), lower.valuePtr() + lower.nonZeros());
  f.inverse_diagonal.resize(n);
  for (int k = 0; k < n; ++k) f.inverse_diagonal[k] = 1.0 / ldlt.vectorD()[k];  // as Eigen's solve
  const auto& p = ldlt.permutationP().indices();
  const auto& p_inverse = ldlt.permutationPinv().indices();
  if (p.size() == n) {
    f.permutation.assign(p.data(), p.data() + n);
    f.inverse_permutation.assign(p_inverse.data(), p_inverse.data() + n);
  } else {  // no ordering: the identity
    for (int k = 0; k < n; ++k) f.permutation.push_back(k), f.inverse_permutation.push_back(k);
  }
  return f;
}

}  // namespace grt
