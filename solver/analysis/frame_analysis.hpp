#pragma once
// Everything the paper measures on one frame of the solid fraction ρ: the interface y(x), its
// power spectrum and peak, and the line-averaged spectrum S̄(k) of ρ with ⟨k⟩ and σ_k. One
// FrameAnalyzer per run (its FFTW plan is made once); used inline during a simulation at the
// analysis cadence and by `grt-kokkos analyze` on the frames of a file. docs/analysis.md
// defines every quantity and how it maps onto /analysis/... of the output file.

#include <vector>

#include "solver/analysis/analysis_field.hpp"
#include "solver/analysis/interface.hpp"
#include "solver/analysis/spectrum.hpp"

namespace grt {

struct FrameAnalysis {
  InterfaceProfile interface;              ///< y(x) per column
  std::vector<double> interface_spectrum;  ///< S_m of y(x) − mean (m²), bins k_per_m()
  SpectrumMoments interface_moments;       ///< its ⟨k⟩, σ_k and peak (amplitude scale: H)
  std::vector<double> mean_line_spectrum;  ///< S̄(k) over all rows of ρ (dimensionless)
  SpectrumMoments solid_fraction_moments;  ///< the paper's ⟨k⟩ and σ_k, and the peak of S̄
};

class FrameAnalyzer {
 public:
  /// For fields of nx columns at spacing dx_m; interface_threshold is the solid fraction at
  /// which the interface is drawn. Throws std::invalid_argument for nx < 2, a bad spacing or a
  /// non-finite threshold.
  FrameAnalyzer(int nx, double dx_m, double interface_threshold);

  double interface_threshold() const { return interface_threshold_; }
  /// The wave numbers of both spectra, k_m = m / (nx·dx), m = 1..⌊nx/2⌋ (1/m).
  const std::vector<double>& k_per_m() const { return spectrum_.k_per_m(); }

  /// Throws std::invalid_argument for an invalid field or one of another nx or dx.
  FrameAnalysis analyze(const AnalysisField& solid_fraction);

 private:
  LineSpectrum spectrum_;
  double interface_threshold_;
};

}  // namespace grt
