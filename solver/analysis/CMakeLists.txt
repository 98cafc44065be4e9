# The paper's analysis of a frame: interface, spectra, <k> and sigma_k. Host-only.
grt_add_layer(grt_analysis FOLDER solver/analysis HOST_ONLY
  SOURCES analysis_field.cpp frame_analysis.cpp interface.cpp onset.cpp spectrum.cpp
  USES grt_kernel_types
  PRIVATE_LIBS FFTW3::fftw3)
add_library(grt::analysis ALIAS grt_analysis)
