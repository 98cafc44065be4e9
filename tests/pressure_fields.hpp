#pragma once
// Inputs of a gas step for tests and benchmarks, built on the host:
// - paper_like_fields: the coefficient field of a granular Rayleigh–Taylor run (packing with
//   bubbles above fingers above a dilute region), for solver convergence and timing;
// - HostGrains: jittered packings of grains moved by random velocities and smoothed to nodes
//   with cloud-in-cell weights (the serial definition of DESIGN.md §1, monolayer conversion),
//   for conservation tests with a moving grain field.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "kernels/node_grid.hpp"
#include "kernels/types/precision.hpp"
#include "node_fields.hpp"
#include "solver/pressure/pressure_system.hpp"

namespace grt::test {

struct GasStepHostFields {
  HostField rho_before, rho_after, ux, uy, p_before;
};

/// The values as the device fields of type Real hold them (a no-op in double builds), so that
/// host references see exactly what the kernels see.
inline HostField rounded_to_real(HostField f) {
  for (auto& v : f.values) v = double(Real(v));
  return f;
}

template <class Mem>
GasStepFields<Mem> to_device(const GasStepHostFields& h) {
  return {to_device<Real, Mem>(h.rho_before, "rho_before"), to_device<Real, Mem>(h.rho_after, "rho_after"),
          to_device<Real, Mem>(h.ux, "ux"), to_device<Real, Mem>(h.uy, "uy"),
          to_device<double, Mem>(h.p_before, "p_before")};
}

/// A snapshot like the paper's at a few hundredths of a second, on any grid of the cell:
/// random packing ρ = 0.58 ± 0.015 in the upper part with `bubbles` air bubbles (ρ = 0.03) of
/// 1–4 mm, fingers (ρ = 0.5) separated by air channels (ρ = 0.04) below a wavy front, and a
/// dilute rain (ρ ≤ 0.04) underneath. Grains fall faster where the packing is looser;
/// ρ after the step differs by up to ±0.01; the old overpressure is a few hundred Pa.
inline GasStepHostFields paper_like_fields(const NodeGrid& g, unsigned seed, int bubbles = 14) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double w = g.width_m(), h = g.height_m();
  struct Ellipse {
    double x, y, a, b;
  };
  std::vector<Ellipse> holes;
  for (int k = 0; k < bubbles; ++k)
    holes.push_back({w * u(rng), h * (0.62 + 0.35 * u(rng)), 1e-3 + 3e-3 * u(rng), 1e-3 + 3e-3 * u(rng)});
  const double phase = 2.0 * grt::pi * u(rng);
  GasStepHostFields f{HostField(g.nx, g.ny), HostField(g.nx, g.ny), HostField(g.nx, g.ny), HostField(g.nx, g.ny),
                      HostField(g.nx, g.ny)};
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x_m(i), y = g.y_m(j);
      const double front = h * (0.55 + 0.03 * std::sin(2.0 * grt::pi * 6.0 * x / w + phase));
      double rho, fall_m_s;
      if (y > front) {
        rho = 0.58 + 0.015 * (2.0 * u(rng) - 1.0), fall_m_s = 0.03;
        for (const auto& e : holes)
          if (std::pow((x - e.x) / e.a, 2) + std::pow((y - e.y) / e.b, 2) < 1.0) rho = 0.03, fall_m_s = 0.2;
      } else if (y > front - 0.15 * h) {
        const bool finger = std::sin(2.0 * grt::pi * 9.0 * x / w + phase) > 0.2;
        rho = finger ? 0.5 : 0.04, fall_m_s = finger ? 0.15 : 0.3;
      } else {
        rho = 0.04 * u(rng), fall_m_s = 0.4;
      }
      f.rho_before(j, i) = rho;
      f.rho_after(j, i) = std::clamp(rho + 0.01 * (2.0 * u(rng) - 1.0), 0.0, 0.62);
      f.ux(j, i) = 0.01 * (2.0 * u(rng) - 1.0);
      f.uy(j, i) = -fall_m_s * (1.0 + 0.1 * (2.0 * u(rng) - 1.0));
      f.p_before(j, i) = 300.0 * std::cos(grt::pi * x / w) * std::cos(grt::pi * y / h);
    }
  return f;
}

/// Grains of one diameter with positions and velocities (host).
struct HostGrains {
  double diameter_m = 0.0;
  std::vector<double> x, y, vx, vy;

  /// A square lattice of spacing 1.05 d (ρ ≈ 0.47) with ±0.2 d jitter (reflected at the walls)
  /// over the upper 60 % of the cell, half a spacing from the walls, with two empty bubbles,
  /// and a grain on each wall; random velocities up to `speed_m_s` in each direction.
  static HostGrains jittered_packing(const NodeGrid& g, double diameter_m, double speed_m_s, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    HostGrains grains;
    grains.diameter_m = diameter_m;
    const double s = 1.05 * diameter_m, w = g.width_m(), h = g.height_m();
    auto reflect = [](double p, double length) { return p < 0.0 ? -p : (p > length ? 2.0 * length - p : p); };
    for (double y = h - 0.5 * s; y >= 0.4 * h; y -= s)
      for (double x = 0.5 * s; x <= w; x += s) {
        const bool in_bubble =
            std::hypot(x - 0.3 * w, y - 0.7 * h) < 0.08 * w || std::hypot(x - 0.7 * w, y - 0.6 * h) < 0.05 * w;
        if (in_bubble) continue;
        grains.add(reflect(x + 0.2 * diameter_m * u(rng), w), reflect(y + 0.2 * diameter_m * u(rng), h),
                   speed_m_s * u(rng), speed_m_s * u(rng));
      }
    grains.add(0.0, 0.5 * h, speed_m_s, 0.0), grains.add(w, 0.7 * h, -speed_m_s, 0.0);
    grains.add(0.5 * w, 0.0, 0.0, speed_m_s), grains.add(0.2 * w, h, 0.0, -speed_m_s);
    return grains;
  }

  void add(double px, double py, double pvx, double pvy) {
    x.push_back(px), y.push_back(py), vx.push_back(pvx), vy.push_back(pvy);
  }

  /// Moves every grain by dt·v, reflecting at the walls.
  void move(const NodeGrid& g, double dt_s) {
    auto reflect = [](double& p, double& v, double length) {
      if (p < 0.0) p = -p, v = -v;
      if (p > length) p = 2.0 * length - p, v = -v;
    };
    for (std::size_t k = 0; k < x.size(); ++k) {
      x[k] += dt_s * vx[k], y[k] += dt_s * vy[k];
      reflect(x[k], vx[k], g.width_m());
      reflect(y[k], vy[k], g.height_m());
    }
  }

  /// Cloud-in-cell smoothing: ρ_n = Σ w V / (A_n d) and u_n = Σ w V v / Σ w V (0 where empty).
  void smooth(const NodeGrid& g, HostField& rho, HostField& ux, HostField& uy) const {
    const double volume = grt::pi * std::pow(diameter_m, 3) / 6.0;
    HostField mass(g.nx, g.ny), px(g.nx, g.ny), py(g.nx, g.ny);
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double fx = std::clamp(x[k] / g.dx_m, 0.0, g.nx - 1.0), fy = std::clamp(y[k] / g.dy_m, 0.0, g.ny - 1.0);
      const int i = std::min(int(fx), g.nx - 2), j = std::min(int(fy), g.ny - 2);
      const double ax = fx - i, ay = fy - j;
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) {
          const double wgt = (di ? ax : 1.0 - ax) * (dj ? ay : 1.0 - ay) * volume;
          mass(j + dj, i + di) += wgt, px(j + dj, i + di) += wgt * vx[k], py(j + dj, i + di) += wgt * vy[k];
        }
    }
    rho = ux = uy = HostField(g.nx, g.ny);
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        rho(j, i) = mass(j, i) / (g.control_area_m2(i, j) * diameter_m);
        if (mass(j, i) > 0.0) ux(j, i) = px(j, i) / mass(j, i), uy(j, i) = py(j, i) / mass(j, i);
      }
  }
};

}  // namespace grt::test
