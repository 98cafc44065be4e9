#pragma once
// The Love–Weber moment of the contact impulses, Σ_c Λ_c ⊗ l_c, from which the mean stress of a
// region of area A follows as σ = Σ_c Λ_c ⊗ l_c / (A Δt): Λ_c = λ_n n + λ_t t is the impulse on
// the contact's first grain, l_c its branch vector, x_i − x_j for a pair and r_i n from the wall
// contact point for a wall contact (Andrade and Avila, or any text on granular stress). In a
// pile, the ratio of its xx and yy parts is the stress ratio K of Janssen's silo.

#include <Kokkos_Core.hpp>

#include "kernels/contact_detection.hpp"
#include "kernels/contact_friction.hpp"
#include "kernels/grains.hpp"
#include "kernels/reductions.hpp"

namespace grt {

struct StressMoment {
  double xx = 0.0, xy = 0.0, yx = 0.0, yy = 0.0;  ///< Σ Λ_a l_b (N·s·m)
  KOKKOS_INLINE_FUNCTION void join(const StressMoment& o) { xx += o.xx, xy += o.xy, yx += o.yx, yy += o.yy; }
};

/// Σ_c Λ_c ⊗ l_c over `contacts` (see the top); `tangential_Ns` empty: frictionless.
template <class ExecSpace>
StressMoment contact_stress_moment(const Contacts<typename ExecSpace::memory_space>& contacts,
                                   const Grains<typename ExecSpace::memory_space>& grains,
                                   const ImpulseView<typename ExecSpace::memory_space>& normal_Ns,
                                   const ImpulseView<typename ExecSpace::memory_space>& tangential_Ns) {
  const auto k = contacts;
  const auto x = grains.position_m;
  const auto d = grains.diameter_m;
  const bool frictional = tangential_Ns.extent(0) > 0;
  Kokkos::View<StressMoment*, typename ExecSpace::memory_space> blocks;
  return deterministic_fold<ExecSpace>(
      "grt::contact_stress_moment", std::size_t(contacts.count),
      KOKKOS_LAMBDA(const std::size_t c, StressMoment& acc) {
        const int i = k.first(c), j = k.second(c);
        const double nx = double(k.normal(c, 0)), ny = double(k.normal(c, 1));
        const double ln = normal_Ns(c), lt = frictional ? tangential_Ns(c) : 0.0;
        const double fx = ln * nx - lt * ny, fy = ln * ny + lt * nx;
        double bx = 0.5 * double(d(i)) * nx, by = 0.5 * double(d(i)) * ny;
        if (!is_wall(j)) bx = double(x(i, 0)) - double(x(j, 0)), by = double(x(i, 1)) - double(x(j, 1));
        acc.xx += fx * bx, acc.xy += fx * by, acc.yx += fy * bx, acc.yy += fy * by;
      },
      blocks);
}

}  // namespace grt
