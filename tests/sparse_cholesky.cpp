#include "sparse_cholesky.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace grt::test {

std::vector<double> sparse_cholesky_solve(int n, const std::vector<MatrixEntry>& entries,
                                          const std::vector<double>& rhs) {
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(entries.size());
  for (const auto& e : entries) triplets.emplace_back(e.row, e.column, e.value);
  Eigen::SparseMatrix<double> matrix(n, n);
  matrix.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(matrix);
  if (llt.info() != Eigen::Success) return {};
  const Eigen::VectorXd x = llt.solve(Eigen::Map<const Eigen::VectorXd>(rhs.data(), n));
  return std::vector<double>(x.data(), x.data() + n);
}

}  // namespace grt::test
