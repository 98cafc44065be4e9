# Physics and orchestration built from the kernels; host-only libraries live here.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(FFTW3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)

add_library(grt_solver STATIC
  build_info.cpp
  checkpoint.cpp
  file_io.cpp
  hdf5_io.cpp
  output_file.cpp
  runtime.cpp
  xdmf.cpp
  "${GRT_BUILD_INFO_CPP}")
add_library(grt::solver ALIAS grt_solver)
add_dependencies(grt_solver grt_git_revision)
target_link_libraries(grt_solver
  PUBLIC grt::kernels Eigen3::Eigen FFTW3::fftw3 HDF5::HDF5 tomlplusplus::tomlplusplus)
