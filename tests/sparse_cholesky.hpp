#pragma once
// A direct sparse solve (Eigen's Cholesky) for reference solutions. Plain C++, so the tests that
// use it do not pass Eigen through nvcc in a CUDA build: sparse_cholesky.cpp is host-only.

#include <vector>

namespace grt::test {

struct MatrixEntry {
  int row;
  int column;
  double value;
};

/// x with A x = rhs, A the symmetric positive-definite n × n matrix given by `entries`
/// (duplicates summed); empty if the factorisation fails.
std::vector<double> sparse_cholesky_solve(int n, const std::vector<MatrixEntry>& entries,
                                          const std::vector<double>& rhs);

}  // namespace grt::test
