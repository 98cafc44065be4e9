#pragma once
// Hamming-windowed power spectra of horizontal lines (the interface y(x), a row of ρ) and
// their moments ⟨k⟩ and σ_k, as in the paper. The definitions, exactly as implemented, are in
// docs/analysis.md; in short, for a line of n samples x_i at spacing dx:
//   Y_m = Σ_i w_i (x_i − x̄) e^{−2πi·m·i/n},  w_i = 0.54 − 0.46 cos(2π i / n)  (periodic Hamming),
//   S_m = c_m |Y_m|² / (n Σ_i w_i²),  c_m = 1 at the Nyquist bin m = n/2 (n even), else 2,
//   k_m = m / (n·dx)  (1/m),  m = 1..⌊n/2⌋.
// x̄ is the plain mean of the line. The bin m = 0 is left out of everything (it only holds
// the window's leakage of the lowest modes and rounding). With this normalisation an on-bin
// sinusoid of amplitude A has Σ_m S_m = A²/2, its variance.

#include <limits>
#include <memory>
#include <vector>

#include "solver/analysis/analysis_field.hpp"

namespace grt {

/// The one-sided power spectrum of real lines of a fixed length, with an FFTW plan made once
/// (FFTW_ESTIMATE, so the plan and the results are the same on every run) and reused for
/// every line. Creating and destroying instances is thread-safe (FFTW's planner is not; a
/// mutex guards it); one instance is used by one thread at a time.
class LineSpectrum {
 public:
  /// Throws std::invalid_argument unless sample_count ≥ 2 and spacing_m is positive and finite.
  LineSpectrum(int sample_count, double spacing_m);

  int sample_count() const { return sample_count_; }
  double spacing_m() const { return spacing_m_; }
  /// ⌊n/2⌋ bins, m = 1..⌊n/2⌋.
  int bin_count() const { return int(k_per_m_.size()); }
  /// k_m = m / (n·dx) for m = 1..⌊n/2⌋ (1/m; the wavelength is 1/k).
  const std::vector<double>& k_per_m() const { return k_per_m_; }
  /// w_i = 0.54 − 0.46 cos(2π i / n), i = 0..n−1.
  const std::vector<double>& window() const { return window_; }

  /// Adds S_m of the line (sample_count() values) to power_sum[m − 1], m = 1..bin_count().
  void add_power(const double* line, double* power_sum);
  /// S_m of the line, m = 1..bin_count().
  std::vector<double> power(const double* line);

 private:
  struct FftwPlan;
  struct FftwPlanDeleter {
    void operator()(FftwPlan* plan) const;
  };

  int sample_count_;
  double spacing_m_;
  double power_normalisation_;  ///< 1 / (n Σ w²)
  std::vector<double> k_per_m_;
  std::vector<double> window_;
  std::unique_ptr<FftwPlan, FftwPlanDeleter> plan_;
};

/// S̄(k): the mean of the spectra of all ny rows of the field, each minus its own mean.
/// Throws std::invalid_argument for an invalid field or one whose rows do not match the
/// spectrum's length and spacing.
std::vector<double> mean_line_spectrum(LineSpectrum& spectrum, const AnalysisField& field);

/// Relative amplitude below which a spectrum counts as "no structure": a line whose
/// deviations from its mean are below 1e-12 of its magnitude is flat up to rounding.
inline constexpr double no_structure_relative_amplitude = 1e-12;

struct SpectrumMoments {
  /// false when the total power is at most (no_structure_relative_amplitude·amplitude_scale)²:
  /// then there is no wave number to report and the three values below are NaN.
  bool has_structure = false;
  double total_power = 0.0;                                         ///< Σ_m S_m
  double mean_k_per_m = std::numeric_limits<double>::quiet_NaN();   ///< ⟨k⟩ = Σ S k / Σ S
  double sigma_k_per_m = std::numeric_limits<double>::quiet_NaN();  ///< σ_k = √(Σ S (k − ⟨k⟩)² / Σ S)
  double peak_k_per_m = std::numeric_limits<double>::quiet_NaN();   ///< k of the largest S (lowest k on ties)
};

/// ⟨k⟩, σ_k and the peak of a spectrum over the bins k_per_m (equal sizes, else
/// std::invalid_argument). amplitude_scale is the magnitude of the raw samples (e.g. max |ρ|
/// or max |y|), which sets the "no structure" floor. σ_k² is computed as the central second
/// moment, which equals the paper's Σ S k² / Σ S − ⟨k⟩² without its cancellation.
SpectrumMoments spectrum_moments(const std::vector<double>& k_per_m, const std::vector<double>& power,
                                 double amplitude_scale);

/// max_i |values[i]|, the amplitude_scale of a set of samples.
double max_magnitude(const std::vector<double>& values);

}  // namespace grt
