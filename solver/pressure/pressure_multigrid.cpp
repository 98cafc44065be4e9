#include "solver/pressure/pressure_multigrid.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "kernels/execution_spaces.hpp"

namespace grt {

template <class ExecSpace>
Multigrid<ExecSpace>::Multigrid(MultigridSettings settings) : settings_(settings) {}

template <class ExecSpace>
bool Multigrid<ExecSpace>::setup(const StencilOperator<Mem>& fine, std::optional<TeamLayout> one_team_layout) {
  const bool same_shape = !levels_.empty() && levels_[0].op.nx == fine.nx && levels_[0].op.ny == fine.ny &&
                          levels_[0].op.nine_point() == fine.nine_point() &&
                          levels_[0].op.has_fixed_nodes() == fine.has_fixed_nodes();
  if (!same_shape) {
    levels_.clear();
    levels_.push_back({fine, Field(), Field(), Field("multigrid.r0", fine.ny, fine.nx), {}, {}});
    while (long(levels_.back().op.nx) * levels_.back().op.ny > settings_.max_coarsest_nodes &&
           CoarseAxis::coarsens(levels_.back().op.nx) && CoarseAxis::coarsens(levels_.back().op.ny)) {
      const std::string label = "multigrid.level" + std::to_string(levels_.size());
      levels_.back().to_coarse =
          OperatorTransfer<Mem>::allocate(levels_.back().op.nx, levels_.back().op.ny, label + ".transfer");
      const int nx = levels_.back().to_coarse.ax.coarse_n, ny = levels_.back().to_coarse.ay.coarse_n;
      levels_.back().coarse_cells = stencil_detail::CoarseCellSums<Mem>(label + ".cells", ny + 1, nx + 1);
      levels_.push_back({StencilOperator<Mem>::allocate(nx, ny, true, fine.has_fixed_nodes(), label),
                         Field(label + ".b", ny, nx),
                         Field(label + ".x", ny, nx),
                         Field(label + ".r", ny, nx),
                         {},
                         {}});
    }
    const auto& bottom = levels_.back().op;
    coarsest_b_ = typename Field::HostMirror("multigrid.coarsest_b", bottom.ny, bottom.nx);
    coarsest_x_ = typename Field::HostMirror("multigrid.coarsest_x", bottom.ny, bottom.nx);
  }
  levels_[0].op = fine;
  if (one_team_layout && level_count() <= MultigridInTeam<Mem>::max_levels) {
    if (*one_team_layout == TeamLayout::rows)
      coarsen_in_one_team<TeamLayout::rows>();
    else
      coarsen_in_one_team<TeamLayout::nodes>();
  } else {
    for (std::size_t l = 1; l < levels_.size(); ++l) {
      const Level& above = levels_[l - 1];
      compute_operator_transfer<ExecSpace>(above.op, above.to_coarse);
      coarsen_operator<ExecSpace>(above.op, above.to_coarse, levels_[l].op, above.coarse_cells);
    }
  }
  const auto& bottom = levels_.back().op;
  auto host_copy = [](const auto& f) { return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), f); };
  const auto storage = host_copy(bottom.storage), face_x = host_copy(bottom.face_x), face_y = host_copy(bottom.face_y),
             rising = host_copy(bottom.rising), falling = host_copy(bottom.falling);
  const auto fixed = host_copy(bottom.fixed);
  CoarsestLevelSolver::HostOperator copy;
  copy.nx = bottom.nx;
  copy.ny = bottom.ny;
  copy.storage = storage.data();
  copy.face_x = face_x.data();
  copy.face_y = face_y.data();
  if (bottom.nine_point()) {
    copy.rising = rising.data();
    copy.falling = falling.data();
  }
  if (bottom.has_fixed_nodes()) copy.fixed = fixed.data();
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
  gauss_seidel_sweeps<ExecSpace>(here.op, here.b, here.x, sweeps);
  compute_residual<ExecSpace>(here.op, here.b, here.x, here.r);
  restrict_transpose<ExecSpace>(here.to_coarse, here.r, below.b);
  zero_fixed_nodes<ExecSpace>(below.op, below.b);
  Kokkos::deep_copy(below.x, 0.0);
  for (int c = 0; c < settings_.cycle_index; ++c) cycle_on(level + 1);
  prolongate<ExecSpace>(here.to_coarse, below.x, here.x, true);
  const int post = level == 0 ? settings_.post_sweeps : settings_.coarse_sweeps;
  gauss_seidel_sweeps<ExecSpace>(here.op, here.b, here.x, post, symmetric_);
}

namespace {

/// view = values, reallocated when the size differs.
template <class T, class Mem>
void upload(const std::vector<T>& values, Kokkos::View<T*, Mem>& view, const char* label) {
  if (view.extent(0) != values.size())
    view = Kokkos::View<T*, Mem>(Kokkos::view_alloc(std::string(label), Kokkos::WithoutInitializing), values.size());
  auto host = Kokkos::create_mirror_view(view);
  std::copy(values.begin(), values.end(), host.data());
  Kokkos::deep_copy(view, host);
}

}  // namespace

template <class ExecSpace>
template <TeamLayout layout>
void Multigrid<ExecSpace>::coarsen_in_one_team() {
  MultigridSetupInTeam<Mem, layout> setup;
  setup.level_count = level_count();
  for (int l = 1; l < level_count(); ++l) {
    const Level &above = levels_[l - 1], &below = levels_[l];
    setup.lines[l] = {above.op, above.to_coarse};
    setup.parents[l] = {above.op, above.to_coarse};
    setup.storage[l] = {above.op, below.op, above.to_coarse};
    setup.cells[l] = {above.op, above.to_coarse, above.coarse_cells};
    setup.couplings[l] = {below.op, above.coarse_cells};
  }
  Kokkos::parallel_for("grt::multigrid_setup_in_one_team", one_team_policy<ExecSpace>(setup), setup);
}

template <class ExecSpace>
std::optional<MultigridInTeam<typename ExecSpace::memory_space>> Multigrid<ExecSpace>::in_team() {
  using InTeam = MultigridInTeam<Mem>;
  if (settings_.cycle_index != 1 || level_count() > InTeam::max_levels) return std::nullopt;
  const CoarsestLevelSolver::Factor f = coarsest_.factor();
  SparseLdltFactor<Mem>& d = device_factor_;
  d.n = f.n;
  upload(f.column_starts, d.column_starts, "multigrid.coarsest_factor.column_starts");
  upload(f.rows, d.rows, "multigrid.coarsest_factor.rows");
  upload(f.values, d.values, "multigrid.coarsest_factor.values");
  upload(f.inverse_diagonal, d.inverse_diagonal, "multigrid.coarsest_factor.inverse_diagonal");
  upload(f.permutation, d.permutation, "multigrid.coarsest_factor.permutation");
  upload(f.inverse_permutation, d.inverse_permutation, "multigrid.coarsest_factor.inverse_permutation");
  if (int(d.work.extent(0)) != f.n) d.work = Kokkos::View<double*, Mem>("multigrid.coarsest_factor.work", f.n);
  InTeam hierarchy;
  hierarchy.level_count = level_count();
  hierarchy.pre_sweeps = settings_.pre_sweeps;
  hierarchy.post_sweeps = settings_.post_sweeps;
  hierarchy.coarse_sweeps = settings_.coarse_sweeps;
  hierarchy.coarsest = d;
  for (int l = 0; l < level_count(); ++l) {
    const Level& level = levels_[l];
    hierarchy.levels[l] = {level.op, level.b, level.x, level.r, level.to_coarse};
  }
  return hierarchy;
}

#define GRT_INSTANTIATE(Space) template class Multigrid<Space>;
GRT_FOR_EACH_EXECUTION_SPACE(GRT_INSTANTIATE)
#undef GRT_INSTANTIATE

}  // namespace grt
