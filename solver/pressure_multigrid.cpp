#include "solver/pressure_multigrid.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <string>

#include "solver/execution_spaces.hpp"

namespace grt {

struct CoarsestLevelSolver::Factorisation {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  int nodes = 0;
};

CoarsestLevelSolver::CoarsestLevelSolver() = default;
CoarsestLevelSolver::~CoarsestLevelSolver() = default;

bool CoarsestLevelSolver::factorise(const HostOperator& op) {
  const int nx = op.nx, ny = op.ny;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(std::size_t(9) * nx * ny);
  auto node = [nx](int j, int i) { return j * nx + i; };
  auto fixed = [&](int j, int i) { return op.fixed.extent(0) > 0 && op.fixed(j, i) != 0; };
  // Couples (j, i) with (jn, in) by conductance t: +t on the diagonal, −t off it unless the
  // neighbour is fixed (its value 0 is eliminated).
  auto couple = [&](int j, int i, int jn, int in, double t) {
    entries.emplace_back(node(j, i), node(j, i), t);
    if (!fixed(jn, in)) entries.emplace_back(node(j, i), node(jn, in), -t);
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      entries.emplace_back(node(j, i), node(j, i), op.storage(j, i));
      if (fixed(j, i)) continue;
      if (i > 0) couple(j, i, j, i - 1, op.face_x(j, i));
      if (i + 1 < nx) couple(j, i, j, i + 1, op.face_x(j, i + 1));
      if (j > 0) couple(j, i, j - 1, i, op.face_y(j, i));
      if (j + 1 < ny) couple(j, i, j + 1, i, op.face_y(j + 1, i));
      if (op.rising.extent(0) == 0) continue;
      if (i > 0 && j > 0) couple(j, i, j - 1, i - 1, op.rising(j, i));
      if (i + 1 < nx && j + 1 < ny) couple(j, i, j + 1, i + 1, op.rising(j + 1, i + 1));
      if (i + 1 < nx && j > 0) couple(j, i, j - 1, i + 1, op.falling(j, i + 1));
      if (i > 0 && j + 1 < ny) couple(j, i, j + 1, i - 1, op.falling(j + 1, i));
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

template <class ExecSpace>
Multigrid<ExecSpace>::Multigrid(MultigridSettings settings) : settings_(settings) {}

template <class ExecSpace>
bool Multigrid<ExecSpace>::setup(const StencilOperator<Mem>& fine) {
  const bool same_shape = !levels_.empty() && levels_[0].op.nx == fine.nx && levels_[0].op.ny == fine.ny &&
                          levels_[0].op.nine_point() == fine.nine_point() &&
                          levels_[0].op.has_fixed_nodes() == fine.has_fixed_nodes();
  if (!same_shape) {
    levels_.clear();
    levels_.push_back({fine, Field(), Field(), Field("multigrid.r0", fine.ny, fine.nx), {}});
    while (long(levels_.back().op.nx) * levels_.back().op.ny > settings_.max_coarsest_nodes &&
           CoarseAxis::coarsens(levels_.back().op.nx) && CoarseAxis::coarsens(levels_.back().op.ny)) {
      const std::string label = "multigrid.level" + std::to_string(levels_.size());
      levels_.back().to_coarse =
          OperatorTransfer<Mem>::allocate(levels_.back().op.nx, levels_.back().op.ny, label + ".transfer");
      const int nx = levels_.back().to_coarse.ax.coarse_n, ny = levels_.back().to_coarse.ay.coarse_n;
      levels_.push_back({StencilOperator<Mem>::allocate(nx, ny, true, fine.has_fixed_nodes(), label),
                         Field(label + ".b", ny, nx),
                         Field(label + ".x", ny, nx),
                         Field(label + ".r", ny, nx),
                         {}});
    }
    const auto& bottom = levels_.back().op;
    coarsest_b_ = typename Field::HostMirror("multigrid.coarsest_b", bottom.ny, bottom.nx);
    coarsest_x_ = typename Field::HostMirror("multigrid.coarsest_x", bottom.ny, bottom.nx);
  }
  levels_[0].op = fine;
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    compute_operator_transfer<ExecSpace>(levels_[l - 1].op, levels_[l - 1].to_coarse);
    coarsen_operator<ExecSpace>(levels_[l - 1].op, levels_[l - 1].to_coarse, levels_[l].op);
  }
  const auto& bottom = levels_.back().op;
  auto host = [](const Field& f) { return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), f); };
  const CoarsestLevelSolver::HostOperator copy{bottom.nx,
                                               bottom.ny,
                                               host(bottom.storage),
                                               host(bottom.face_x),
                                               host(bottom.face_y),
                                               host(bottom.rising),
                                               host(bottom.falling),
                                               Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bottom.fixed)};
  return coarsest_.factorise(copy);
}

template <class ExecSpace>
void Multigrid<ExecSpace>::cycle(const Field& b, const Field& x) {
  levels_[0].b = b;
  levels_[0].x = x;
  symmetric_ = false;
  cycle_on(0);
}

template <class ExecSpace>
void Multigrid<ExecSpace>::precondition(const Field& r, const Field& z) {
  Kokkos::deep_copy(z, 0.0);
  levels_[0].b = r;
  levels_[0].x = z;
  symmetric_ = true;
  cycle_on(0);
}

template <class ExecSpace>
void Multigrid<ExecSpace>::solve_coarsest() {
  Level& bottom = levels_.back();
  Kokkos::deep_copy(coarsest_b_, bottom.b);
  coarsest_.solve(coarsest_b_.data(), coarsest_x_.data());
  Kokkos::deep_copy(bottom.x, coarsest_x_);
}

template <class ExecSpace>
void Multigrid<ExecSpace>::cycle_on(int level) {
  if (level + 1 == level_count()) {
    solve_coarsest();
    return;
  }
  Level& here = levels_[level];
  Level& below = levels_[level + 1];
  const int sweeps = level == 0 ? settings_.pre_sweeps : settings_.coarse_sweeps;
  for (int s = 0; s < sweeps; ++s) gauss_seidel_sweep<ExecSpace>(here.op, here.b, here.x);
  compute_residual<ExecSpace>(here.op, here.b, here.x, here.r);
  restrict_transpose<ExecSpace>(here.to_coarse, here.r, below.b);
  zero_fixed_nodes<ExecSpace>(below.op, below.b);
  Kokkos::deep_copy(below.x, 0.0);
  for (int c = 0; c < settings_.cycle_index; ++c) cycle_on(level + 1);
  prolongate<ExecSpace>(here.to_coarse, below.x, here.x, true);
  const int post = level == 0 ? settings_.post_sweeps : settings_.coarse_sweeps;
  for (int s = 0; s < post; ++s) gauss_seidel_sweep<ExecSpace>(here.op, here.b, here.x, symmetric_);
}

#define GRT_INSTANTIATE(Space) template class Multigrid<Space>;
GRT_FOR_EACH_EXECUTION_SPACE(GRT_INSTANTIATE)
#undef GRT_INSTANTIATE

}  // namespace grt
