// The paper's analysis on synthetic fields with known answers: interface heights (sub-node
// interpolation, dilute top layer, columns without a crossing), Hamming-windowed spectra
// against a direct DFT, ⟨k⟩ and σ_k of on-bin and off-bin sinusoids within the window's
// leakage, the power-weighted mean of two modes, "no structure" for flat fields, the peak.
// Host-only code (FFTW), so there is no backend to parametrise over; determinism is checked
// bitwise between analyzers and repeated calls.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include "kernels/kokkos_compat.hpp"
#include "solver/analysis/frame_analysis.hpp"

namespace {

using grt::AnalysisField;
using grt::ColumnInterfaceKind;

constexpr double threshold = 0.3;
constexpr double packed = 0.6;

// The paper's grid at d = 140 µm: 161 columns at 0.35 mm.
constexpr int paper_nx = 161;
constexpr double paper_dx_m = 0.35e-3;

template <class Rho>
AnalysisField make_field(int nx, int ny, double dx_m, double dy_m, Rho rho) {
  AnalysisField f{nx, ny, dx_m, dy_m, std::vector<double>(std::size_t(nx) * ny)};
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) f.values[std::size_t(j) * nx + i] = rho(i, j);
  return f;
}

// Dense above `crossing_m`, dilute below, linear in y through the threshold over ±1.5 dy, so
// the two nodes that bracket the crossing lie on the straight part and linear interpolation
// between them recovers crossing_m up to rounding.
double ramp(double y_m, double crossing_m, double dy_m) {
  return std::clamp(threshold + 0.2 * (y_m - crossing_m) / dy_m, 0.0, packed);
}

std::vector<double> sine_line(int n, double modes, double amplitude, double phase, double offset = 0.0) {
  std::vector<double> line(n);
  for (int i = 0; i < n; ++i) line[i] = offset + amplitude * std::sin(2.0 * grt::pi * modes * i / n + phase);
  return line;
}

// σ_k of an on-bin mode m (2 ≤ m, 2m + 2 < n) under the periodic Hamming window, in bins:
// the window is 0.54 − 0.23 e^{iθ} − 0.23 e^{−iθ}, so the mode's power lies in bins m − 1, m,
// m + 1 in the ratio 0.23² : 0.54² : 0.23², symmetric about m.
const double hamming_on_bin_sigma_bins = std::sqrt(2 * 0.23 * 0.23 / (0.54 * 0.54 + 2 * 0.23 * 0.23));

// S_m by the definition in docs/analysis.md, summed directly (O(n²)).
std::vector<double> reference_power(const std::vector<double>& line) {
  const int n = int(line.size());
  double mean = 0.0;
  for (double v : line) mean += v / n;
  std::vector<double> windowed(n);
  double window_energy = 0.0;
  for (int i = 0; i < n; ++i) {
    const double w = 0.54 - 0.46 * std::cos(2.0 * grt::pi * i / n);
    windowed[i] = w * (line[i] - mean);
    window_energy += w * w;
  }
  std::vector<double> power;
  for (int m = 1; m <= n / 2; ++m) {
    std::complex<double> y = 0.0;
    for (int i = 0; i < n; ++i) y += windowed[i] * std::polar(1.0, -2.0 * grt::pi * double(m) * i / n);
    power.push_back((2 * m == n ? 1.0 : 2.0) * std::norm(y) / (n * window_energy));
  }
  return power;
}

void expect_no_structure(const grt::SpectrumMoments& m) {
  EXPECT_FALSE(m.has_structure);
  EXPECT_TRUE(std::isnan(m.mean_k_per_m));
  EXPECT_TRUE(std::isnan(m.sigma_k_per_m));
  EXPECT_TRUE(std::isnan(m.peak_k_per_m));
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// ---------------------------------------------------------------- interface

TEST(Interface, RampsBelowADiluteTopGiveTheirCrossingHeights) {
  const int nx = 57, ny = 40;
  const double dx = 1e-3, dy = 0.8e-3;
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> crossing(2 * dy, (ny - 8) * dy);
  std::uniform_int_distribution<int> gap_rows(0, 4);  // a dilute layer above the packing
  std::vector<double> crossing_m(nx);
  std::vector<int> gap(nx);
  for (int i = 0; i < nx; ++i) crossing_m[i] = crossing(rng), gap[i] = gap_rows(rng);
  const auto rho = make_field(nx, ny, dx, dy,
                              [&](int i, int j) { return j >= ny - gap[i] ? 0.05 : ramp(j * dy, crossing_m[i], dy); });
  const auto profile = grt::find_interface(rho, threshold);
  ASSERT_EQ(profile.height_m.size(), std::size_t(nx));
  for (int i = 0; i < nx; ++i) {
    EXPECT_EQ(profile.kind[i], ColumnInterfaceKind::crossing) << "column " << i;
    EXPECT_NEAR(profile.height_m[i], crossing_m[i], 1e-12 * dy) << "column " << i;
  }
}

TEST(Interface, SharpStepLiesWhereTheLineBetweenTheNodesCrossesTheThreshold) {
  // ρ = 0.6 at node 13 and 0 at node 12: the line crosses 0.3 halfway, at y = 12.5 dy.
  const double dy = 0.5e-3;
  const auto rho = make_field(3, 30, 1e-3, dy, [](int, int j) { return j >= 13 ? packed : 0.0; });
  for (double y : grt::find_interface(rho, threshold).height_m) EXPECT_NEAR(y, 12.5 * dy, 1e-15);
}

TEST(Interface, NodeExactlyAtTheThresholdCountsAsDense) {
  const double dy = 0.35e-3;
  const auto rho = make_field(2, 20, 1e-3, dy, [](int, int j) { return j > 5 ? packed : j == 5 ? threshold : 0.0; });
  const auto c = grt::find_column_interface(rho, 0, threshold);
  EXPECT_EQ(c.kind, ColumnInterfaceKind::crossing);
  EXPECT_NEAR(c.height_m, 5 * dy, 1e-15);
}

TEST(Interface, FirstCrossingFromTheTopWinsOverABubbleBelow) {
  // Packing, an air bubble at rows 10–12, packing again, air below row 4: moving down from
  // the top, ρ first drops below the threshold at the bubble's roof, between rows 13 and 12.
  const double dy = 1e-3;
  const auto rho = make_field(4, 30, 1e-3, dy, [](int, int j) { return (j >= 10 && j <= 12) || j < 4 ? 0.0 : packed; });
  for (double y : grt::find_interface(rho, threshold).height_m) EXPECT_NEAR(y, 12.5 * dy, 1e-15);
}

TEST(Interface, PassesOverTheLidRow) {
  // A packing pressed against the lid (t = 0): dense on the lid, just dilute in the row below it
  // (the lid's layering; 490 um seed 2 of the scale series: 0.37, 0.29), dense down to row 10
  // and air below. The interface is the packing's bottom, not the lid.
  const int ny = 30;
  const double dy = 1e-3;
  const auto rho = make_field(3, ny, 1e-3, dy, [](int, int j) {
    return j == ny - 1 ? 0.37 : j == ny - 2 ? 0.29 : j >= 10 ? packed : 0.0;
  });
  for (double y : grt::find_interface(rho, threshold).height_m) EXPECT_NEAR(y, 9.5 * dy, 1e-15);
  // Only the lid row dense: no packing at all.
  const auto lid_only = make_field(3, ny, 1e-3, dy, [](int, int j) { return j == ny - 1 ? packed : 0.0; });
  EXPECT_EQ(grt::find_column_interface(lid_only, 1, threshold).kind, ColumnInterfaceKind::no_grains);
}

TEST(Interface, ColumnsWithoutACrossing) {
  const int ny = 12;
  const double dy = 1e-3, height = (ny - 1) * dy;
  // Columns: empty; dilute everywhere (below the threshold); dense everywhere; a dilute top
  // layer over packing that reaches the floor.
  const auto rho = make_field(4, ny, 1e-3, dy, [](int i, int j) {
    switch (i) {
      case 0:
        return 0.0;
      case 1:
        return 0.29;
      case 2:
        return packed;
      default:
        return j >= 9 ? 0.05 : packed;
    }
  });
  const auto p = grt::find_interface(rho, threshold);
  EXPECT_EQ(p.kind[0], ColumnInterfaceKind::no_grains);
  EXPECT_EQ(p.kind[1], ColumnInterfaceKind::no_grains);
  EXPECT_EQ(p.kind[2], ColumnInterfaceKind::dense_to_bottom);
  EXPECT_EQ(p.kind[3], ColumnInterfaceKind::dense_to_bottom);
  EXPECT_DOUBLE_EQ(p.height_m[0], height);
  EXPECT_DOUBLE_EQ(p.height_m[1], height);
  EXPECT_EQ(p.height_m[2], 0.0);
  EXPECT_EQ(p.height_m[3], 0.0);
}

TEST(Interface, SingleRowField) {
  const auto dense = make_field(3, 1, 1e-3, 1e-3, [](int, int) { return packed; });
  const auto empty = make_field(3, 1, 1e-3, 1e-3, [](int, int) { return 0.0; });
  EXPECT_EQ(grt::find_column_interface(dense, 1, threshold).kind, ColumnInterfaceKind::dense_to_bottom);
  EXPECT_EQ(grt::find_column_interface(empty, 1, threshold).kind, ColumnInterfaceKind::no_grains);
  EXPECT_EQ(grt::find_column_interface(empty, 1, threshold).height_m, 0.0);  // H = 0 for one row
}

TEST(Interface, RejectsInvalidInput) {
  auto rho = make_field(5, 4, 1e-3, 1e-3, [](int, int) { return packed; });
  EXPECT_THROW(grt::find_interface(rho, std::nan("")), std::invalid_argument);
  rho.values[7] = std::nan("");
  EXPECT_THROW(grt::find_interface(rho, threshold), std::invalid_argument);
  rho.values.pop_back();
  EXPECT_THROW(grt::find_interface(rho, threshold), std::invalid_argument);
  EXPECT_THROW(grt::find_interface(AnalysisField{1, 4, 1e-3, 1e-3, std::vector<double>(4, 0.0)}, threshold),
               std::invalid_argument);
  EXPECT_THROW(grt::find_interface(AnalysisField{2, 2, 0.0, 1e-3, std::vector<double>(4, 0.0)}, threshold),
               std::invalid_argument);
}

// ---------------------------------------------------------------- line spectrum

TEST(LineSpectrum, WaveNumbersAndWindow) {
  for (const int n : {160, 161}) {
    grt::LineSpectrum s(n, paper_dx_m);
    ASSERT_EQ(s.bin_count(), n / 2);
    for (int m = 1; m <= n / 2; ++m) EXPECT_DOUBLE_EQ(s.k_per_m()[m - 1], m / (n * paper_dx_m));
    EXPECT_DOUBLE_EQ(s.window()[0], 0.08);
    EXPECT_NEAR(s.window()[(n + 1) / 2], n % 2 ? 1.0 - 0.46 * (1 - std::cos(grt::pi / n)) : 1.0, 1e-15);
  }
}

TEST(LineSpectrum, MatchesADirectDft) {
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> value(0.0, 0.6);
  for (const int n : {2, 3, 16, 160, 161}) {
    grt::LineSpectrum s(n, 1e-3);
    for (int trial = 0; trial < 3; ++trial) {
      std::vector<double> line(n);
      for (double& v : line) v = value(rng);
      const auto expected = reference_power(line);
      const auto got = s.power(line.data());
      double total = 0.0;
      for (double p : expected) total += p;
      ASSERT_EQ(got.size(), expected.size());
      // Both are sums of n rounded terms: agreement to ~n·ε of the total power.
      for (std::size_t m = 0; m < got.size(); ++m) EXPECT_NEAR(got[m], expected[m], 1e-12 * total) << n << " " << m;
    }
  }
}

TEST(LineSpectrum, OnBinSinusoidHasItsWaveNumberWithinTheHammingLeakage) {
  // An integer number m of periods across the n samples (λ = n·dx/m): ⟨k⟩ = 1/λ and σ_k is the
  // window's leakage width, 0.516 Δk (Δk = 1/(n·dx)), both exact up to rounding; the power
  // sits in bins m−1..m+1 only and adds up to the variance A²/2.
  for (const int n : {160, 161}) {
    grt::LineSpectrum s(n, paper_dx_m);
    const double dk = 1.0 / (n * paper_dx_m);
    for (const int m : {2, 7, 20, (n - 3) / 2}) {
      for (const double phase : {0.0, 0.9, 2.3}) {
        const double amplitude = 2e-3;
        const auto power = s.power(sine_line(n, m, amplitude, phase, 0.04).data());
        const auto moments = grt::spectrum_moments(s.k_per_m(), power, 0.042);
        ASSERT_TRUE(moments.has_structure);
        EXPECT_NEAR(moments.mean_k_per_m, m * dk, 1e-12 * m * dk) << n << " " << m;
        EXPECT_NEAR(moments.sigma_k_per_m, hamming_on_bin_sigma_bins * dk, 1e-9 * dk) << n << " " << m;
        EXPECT_DOUBLE_EQ(moments.peak_k_per_m, m * dk);
        EXPECT_NEAR(moments.total_power, amplitude * amplitude / 2, 1e-12 * amplitude * amplitude);
        EXPECT_NEAR(power[m] / power[m - 1], 0.23 * 0.23 / (0.54 * 0.54), 1e-10);
        for (int b = 1; b <= n / 2; ++b) {
          const double outside_leakage = std::abs(b - m) > 1 ? power[b - 1] : 0.0;
          EXPECT_LT(outside_leakage, 1e-24 * moments.total_power) << n << " " << m << " " << b;
        }
      }
    }
  }
}

TEST(LineSpectrum, OffBinSinusoidStaysWithinTheMeasuredLeakageBound) {
  // m periods across the wall-to-wall width W = (n−1)·dx put the mode m/(n−1) bins off the
  // DFT grid. A scan of m = 3..n/2−3, offsets 0..0.5 bin and 7 phases at n = 161 gives
  // |⟨k⟩ − 1/λ| ≤ 0.023 Δk and σ_k ≤ 1.013 Δk (docs/analysis.md); we test 0.03 and 1.05.
  const int n = paper_nx;
  grt::LineSpectrum s(n, paper_dx_m);
  const double dk = 1.0 / (n * paper_dx_m), width_m = (n - 1) * paper_dx_m;
  for (const int m : {3, 8, 20, 40, 77}) {
    for (const double offset_bins : {double(m) / (n - 1), 0.5}) {
      for (const double phase : {0.0, 1.1, 2.7}) {
        const double modes = m + offset_bins;
        const auto moments = grt::spectrum_moments(s.k_per_m(), s.power(sine_line(n, modes, 1.0, phase).data()), 1.0);
        EXPECT_NEAR(moments.mean_k_per_m, modes * dk, 0.03 * dk) << m << " " << offset_bins;
        EXPECT_LE(moments.sigma_k_per_m, 1.05 * dk) << m << " " << offset_bins;
      }
    }
    EXPECT_NEAR(double(m) / width_m, (m + double(m) / (n - 1)) * dk, 1e-9 * dk);  // the same mode
  }
}

TEST(LineSpectrum, TwoModesGiveThePowerWeightedMean) {
  // Modes 3 bins or more apart have disjoint leakage bins, so each keeps its power A²/2,
  // its mean k_m and the leakage variance: the mixture's ⟨k⟩ and σ_k follow in closed form.
  const int n = paper_nx;
  grt::LineSpectrum s(n, paper_dx_m);
  const double dk = 1.0 / (n * paper_dx_m);
  const int m1 = 6, m2 = 19;
  const double a1 = 0.2, a2 = 0.07;
  std::vector<double> line = sine_line(n, m1, a1, 0.4);
  const auto mode2 = sine_line(n, m2, a2, 1.7);
  for (int i = 0; i < n; ++i) line[i] += mode2[i];
  const auto moments = grt::spectrum_moments(s.k_per_m(), s.power(line.data()), 0.3);
  const double p1 = a1 * a1, p2 = a2 * a2, k1 = m1 * dk, k2 = m2 * dk;
  const double mean_k = (p1 * k1 + p2 * k2) / (p1 + p2);
  const double leakage = hamming_on_bin_sigma_bins * dk;
  const double variance =
      leakage * leakage + (p1 * (k1 - mean_k) * (k1 - mean_k) + p2 * (k2 - mean_k) * (k2 - mean_k)) / (p1 + p2);
  EXPECT_NEAR(moments.mean_k_per_m, mean_k, 1e-12 * mean_k);
  EXPECT_NEAR(moments.sigma_k_per_m, std::sqrt(variance), 1e-10 * std::sqrt(variance));
  EXPECT_DOUBLE_EQ(moments.peak_k_per_m, k1);
}

TEST(LineSpectrum, PeakIsTheLargestBinAndTheLowestKOnTies) {
  const std::vector<double> k{1.0, 2.0, 3.0, 4.0};
  EXPECT_EQ(grt::spectrum_moments(k, {0.0, 3.0, 1.0, 3.0}, 1.0).peak_k_per_m, 2.0);
  EXPECT_EQ(grt::spectrum_moments(k, {0.0, 1.0, 1.0, 5.0}, 1.0).peak_k_per_m, 4.0);
  // The weaker mode of two does not win, however far its leakage reaches.
  grt::LineSpectrum s(paper_nx, paper_dx_m);
  std::vector<double> line = sine_line(paper_nx, 5, 0.05, 0.0);
  const auto strong = sine_line(paper_nx, 31, 0.06, 0.3);
  for (int i = 0; i < paper_nx; ++i) line[i] += strong[i];
  EXPECT_DOUBLE_EQ(grt::spectrum_moments(s.k_per_m(), s.power(line.data()), 0.11).peak_k_per_m, s.k_per_m()[30]);
  EXPECT_THROW(grt::spectrum_moments(k, {1.0, 2.0}, 1.0), std::invalid_argument);
}

TEST(LineSpectrum, RejectsBadLengthsAndSpacings) {
  EXPECT_THROW(grt::LineSpectrum(1, 1e-3), std::invalid_argument);
  EXPECT_THROW(grt::LineSpectrum(16, 0.0), std::invalid_argument);
  EXPECT_THROW(grt::LineSpectrum(16, std::nan("")), std::invalid_argument);
  grt::LineSpectrum s(16, 1e-3);
  const auto rho = make_field(17, 3, 1e-3, 1e-3, [](int, int) { return 0.5; });
  EXPECT_THROW(grt::mean_line_spectrum(s, rho), std::invalid_argument);
  const auto other_spacing = make_field(16, 3, 2e-3, 1e-3, [](int, int) { return 0.5; });
  EXPECT_THROW(grt::mean_line_spectrum(s, other_spacing), std::invalid_argument);
}

// ---------------------------------------------------------------- solid-fraction spectrum S̄

TEST(MeanLineSpectrum, SinusoidalDensityFieldGivesTheModeOfItsWavelength) {
  // Every row the same mode with its own amplitude, phase and mean (the means are removed
  // per row, so they leave no trace): S̄ is a sum of identical three-bin groups.
  const int nx = paper_nx, ny = 37, m = 11;
  const auto rho = make_field(nx, ny, paper_dx_m, paper_dx_m, [](int i, int j) {
    const double amplitude = 0.02 + 0.01 * (j % 5), phase = 0.37 * j, mean = 0.6 * j / (ny - 1);
    return mean + amplitude * std::sin(2.0 * grt::pi * m * i / nx + phase);
  });
  grt::LineSpectrum s(nx, paper_dx_m);
  const auto moments = grt::spectrum_moments(s.k_per_m(), grt::mean_line_spectrum(s, rho), 0.66);
  const double wavelength_m = nx * paper_dx_m / m, dk = 1.0 / (nx * paper_dx_m);
  EXPECT_NEAR(moments.mean_k_per_m, 1.0 / wavelength_m, 1e-12 / wavelength_m);
  EXPECT_NEAR(moments.sigma_k_per_m, hamming_on_bin_sigma_bins * dk, 1e-9 * dk);
  EXPECT_DOUBLE_EQ(moments.peak_k_per_m, m * dk);
  double mean_square_amplitude = 0.0;  // Σ S̄ = mean over rows of A_j²/2
  for (int j = 0; j < ny; ++j) mean_square_amplitude += std::pow(0.02 + 0.01 * (j % 5), 2) / (2 * ny);
  EXPECT_NEAR(moments.total_power, mean_square_amplitude, 1e-12 * mean_square_amplitude);
}

TEST(MeanLineSpectrum, FlatFieldsHaveNoStructure) {
  grt::LineSpectrum s(paper_nx, paper_dx_m);
  const auto check = [&](auto rho_of) {
    const auto rho = make_field(paper_nx, 50, paper_dx_m, paper_dx_m, rho_of);
    expect_no_structure(
        grt::spectrum_moments(s.k_per_m(), grt::mean_line_spectrum(s, rho), grt::max_magnitude(rho.values)));
  };
  check([](int, int) { return 0.0; });
  check([](int, int) { return 0.58; });
  check([](int, int j) { return j > 20 ? 0.58 : j == 20 ? 0.31 : 0.01; });  // a flat interface
  // The floor is relative: a real structure 1e-9 of the field's magnitude is still seen.
  const auto faint = make_field(paper_nx, 50, paper_dx_m, paper_dx_m,
                                [](int i, int) { return 0.58 + 1e-9 * std::sin(2.0 * grt::pi * 9 * i / paper_nx); });
  const auto moments = grt::spectrum_moments(s.k_per_m(), grt::mean_line_spectrum(s, faint), 0.58);
  ASSERT_TRUE(moments.has_structure);
  EXPECT_NEAR(moments.mean_k_per_m, s.k_per_m()[8], 1e-6 * s.k_per_m()[8]);
}

// ---------------------------------------------------------------- one frame

AnalysisField sinusoidal_interface_frame(int nx, int ny, double dx, double dy, int modes, double amplitude_m,
                                         std::vector<double>& crossing_m) {
  crossing_m.resize(nx);
  for (int i = 0; i < nx; ++i)
    crossing_m[i] = 0.5 * (ny - 1) * dy + amplitude_m * std::sin(2.0 * grt::pi * modes * i / nx);
  return make_field(nx, ny, dx, dy, [&](int i, int j) { return j >= ny - 3 ? 0.02 : ramp(j * dy, crossing_m[i], dy); });
}

TEST(FrameAnalyzer, SinusoidalInterfaceIsFoundAndGivesItsWaveNumber) {
  const int nx = paper_nx, ny = 120, m = 9;
  const double dy = paper_dx_m, dk = 1.0 / (nx * paper_dx_m);
  std::vector<double> crossing_m;
  const auto rho = sinusoidal_interface_frame(nx, ny, paper_dx_m, dy, m, 6 * dy, crossing_m);
  grt::FrameAnalyzer analyzer(nx, paper_dx_m, threshold);
  const auto a = analyzer.analyze(rho);
  for (int i = 0; i < nx; ++i) ASSERT_NEAR(a.interface.height_m[i], crossing_m[i], 1e-12 * dy) << i;
  EXPECT_NEAR(a.interface_moments.mean_k_per_m, m * dk, 1e-9 * m * dk);
  EXPECT_NEAR(a.interface_moments.sigma_k_per_m, hamming_on_bin_sigma_bins * dk, 1e-6 * dk);
  EXPECT_DOUBLE_EQ(a.interface_moments.peak_k_per_m, m * dk);
  // The rows the interface sweeps through are square-ish waves of the same period: S̄ peaks
  // at the mode, and its harmonics can only raise ⟨k⟩.
  EXPECT_DOUBLE_EQ(a.solid_fraction_moments.peak_k_per_m, m * dk);
  EXPECT_GT(a.solid_fraction_moments.mean_k_per_m, (m - hamming_on_bin_sigma_bins) * dk);
  EXPECT_EQ(a.interface_spectrum.size(), analyzer.k_per_m().size());
  EXPECT_EQ(a.mean_line_spectrum.size(), analyzer.k_per_m().size());
}

TEST(FrameAnalyzer, FlatInterfaceHasNoStructure) {
  const auto rho = make_field(paper_nx, 60, paper_dx_m, paper_dx_m,
                              [](int, int j) { return ramp(j * paper_dx_m, 0.01, paper_dx_m); });
  grt::FrameAnalyzer analyzer(paper_nx, paper_dx_m, threshold);
  const auto a = analyzer.analyze(rho);
  expect_no_structure(a.interface_moments);
  expect_no_structure(a.solid_fraction_moments);
  EXPECT_THROW(grt::FrameAnalyzer(paper_nx, paper_dx_m, std::nan("")), std::invalid_argument);
}

TEST(FrameAnalyzer, ResultsAreBitwiseReproducible) {
  std::mt19937 rng(2007);
  std::uniform_real_distribution<double> value(0.0, 0.62);
  const auto rho = make_field(paper_nx, 80, paper_dx_m, paper_dx_m, [&](int, int) { return value(rng); });
  grt::FrameAnalyzer first(paper_nx, paper_dx_m, threshold), second(paper_nx, paper_dx_m, threshold);
  const auto a = first.analyze(rho), b = second.analyze(rho), c = first.analyze(rho);
  for (const auto* other : {&b, &c}) {
    EXPECT_TRUE(bitwise_equal(a.interface.height_m, other->interface.height_m));
    EXPECT_TRUE(bitwise_equal(a.interface_spectrum, other->interface_spectrum));
    EXPECT_TRUE(bitwise_equal(a.mean_line_spectrum, other->mean_line_spectrum));
    EXPECT_EQ(std::memcmp(&a.solid_fraction_moments.mean_k_per_m, &other->solid_fraction_moments.mean_k_per_m,
                          sizeof(double)),
              0);
  }
}

}  // namespace
