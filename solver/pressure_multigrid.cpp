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

bool CoarsestLevelSolver::factorise(int nx, int ny, const double* storage, const double* face_x, const double* face_y) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(std::size_t(5) * nx * ny);
  auto node = [nx](int j, int i) { return j * nx + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double west = face_x[j * (nx + 1) + i], east = face_x[j * (nx + 1) + i + 1];
      const double south = face_y[j * nx + i], north = face_y[(j + 1) * nx + i];
      entries.emplace_back(node(j, i), node(j, i), storage[node(j, i)] + west + east + south + north);
      // Every off-diagonal position is entered, zero or not, so the pattern depends only on
      // the size and the symbolic analysis could be kept.
      if (i > 0) entries.emplace_back(node(j, i), node(j, i - 1), -west);
      if (i + 1 < nx) entries.emplace_back(node(j, i), node(j, i + 1), -east);
      if (j > 0) entries.emplace_back(node(j, i), node(j - 1, i), -south);
      if (j + 1 < ny) entries.emplace_back(node(j, i), node(j + 1, i), -north);
    }
  Eigen::SparseMatrix<double> matrix(nx * ny, nx * ny);
  matrix.setFromTriplets(entries.begin(), entries.end());
  if (!factorisation_) factorisation_ = std::make_unique<Factorisation>();
  factorisation_->nodes = nx * ny;
  factorisation_->ldlt.compute(matrix);
  if (factorisation_->ldlt.info() != Eigen::Success) return false;
  const auto d = factorisation_->ldlt.vectorD();
  return (d.array() > 0.0).all();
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
                          levels_[0].op.has_fixed_nodes() == fine.has_fixed_nodes();
  if (!same_shape) {
    levels_.clear();
    levels_.push_back({fine, Field(), Field(), Field("multigrid.r0", fine.ny, fine.nx)});
    while (long(levels_.back().op.nx) * levels_.back().op.ny > settings_.max_coarsest_nodes &&
           CoarseAxis::coarsens(levels_.back().op.nx) && CoarseAxis::coarsens(levels_.back().op.ny)) {
      const auto& above = levels_.back().op;
      const int nx = CoarseAxis::for_fine(above.nx).coarse_n, ny = CoarseAxis::for_fine(above.ny).coarse_n;
      const std::string label = "multigrid.level" + std::to_string(levels_.size());
      levels_.push_back({StencilOperator<Mem>::allocate(nx, ny, fine.has_fixed_nodes(), label),
                         Field(label + ".b", ny, nx), Field(label + ".x", ny, nx), Field(label + ".r", ny, nx)});
    }
    const auto& bottom = levels_.back().op;
    coarsest_b_ = typename Field::HostMirror("multigrid.coarsest_b", bottom.ny, bottom.nx);
    coarsest_x_ = typename Field::HostMirror("multigrid.coarsest_x", bottom.ny, bottom.nx);
  }
  levels_[0].op = fine;
  for (std::size_t l = 1; l < levels_.size(); ++l) coarsen_operator<ExecSpace>(levels_[l - 1].op, levels_[l].op);
  const auto& bottom = levels_.back().op;
  const auto storage = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bottom.storage);
  const auto face_x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bottom.face_x);
  const auto face_y = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bottom.face_y);
  return coarsest_.factorise(bottom.nx, bottom.ny, storage.data(), face_x.data(), face_y.data());
}

template <class ExecSpace>
void Multigrid<ExecSpace>::cycle(const Field& b, const Field& x) {
  levels_[0].b = b;
  levels_[0].x = x;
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
  for (int s = 0; s < settings_.pre_sweeps; ++s) red_black_sweep<ExecSpace>(here.op, here.b, here.x, Colour::red);
  compute_residual<ExecSpace>(here.op, here.b, here.x, here.r);
  restrict_full_weighting<ExecSpace>(here.r, below.b);
  zero_fixed_nodes<ExecSpace>(below.op, below.b);
  Kokkos::deep_copy(below.x, 0.0);
  for (int c = 0; c < settings_.cycle_index; ++c) cycle_on(level + 1);
  prolongate_bilinear<ExecSpace>(below.x, here.x, true);
  for (int s = 0; s < settings_.post_sweeps; ++s) red_black_sweep<ExecSpace>(here.op, here.b, here.x, Colour::black);
}

#define GRT_INSTANTIATE(Space) template class Multigrid<Space>;
GRT_FOR_EACH_EXECUTION_SPACE(GRT_INSTANTIATE)
#undef GRT_INSTANTIATE

}  // namespace grt
