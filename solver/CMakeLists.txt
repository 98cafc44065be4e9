# The physics built from the kernels, one folder and one library per layer (docs/architecture.md).
# Host-only libraries (TOML, HDF5, FFTW, Eigen) are linked privately by host-only layers alone.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(FFTW3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)

add_subdirectory(scene)
add_subdirectory(analysis)
add_subdirectory(io)
add_subdirectory(pressure)
add_subdirectory(model)
add_subdirectory(run)
