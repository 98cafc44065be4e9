# The command-line program. The executable is host-only (command line, analyze, ensemble, progress,
# signals, start-up) and links no Kokkos; run and info load the device module,
# grt-kokkos-device.so beside it (apps/grt-kokkos/device_session.hpp), which starts Kokkos. A CUDA
# build without a GPU driver thus still runs --help, --version, analyze and info.
find_package(CLI11 REQUIRED)
grt_add_layer(grt_app_host FOLDER apps/grt-kokkos HOST_ONLY
  SOURCES grt-kokkos/analyze_command.cpp grt-kokkos/device_module.cpp grt-kokkos/interrupt.cpp
          grt-kokkos/progress.cpp grt-kokkos/runtime.cpp
  USES grt_scene grt_analysis grt_io grt_run_interface
  PRIVATE_LIBS ${CMAKE_DL_LIBS})
# The ensemble command and MPI, in the executable only: the device module never links MPI.
if(GRT_HAVE_MPI)
  set(grt_process_group grt-kokkos/process_group_mpi.cpp)
  set(grt_mpi_libs MPI::MPI_CXX)
else()
  set(grt_process_group grt-kokkos/process_group_single.cpp)
  set(grt_mpi_libs "")
endif()
grt_add_layer(grt_app_ensemble FOLDER apps/grt-kokkos HOST_ONLY
  SOURCES grt-kokkos/ensemble_command.cpp grt-kokkos/ensemble_members.cpp grt-kokkos/ensemble_summary.cpp
          grt-kokkos/member_files.cpp ${grt_process_group}
  USES grt_app_host
  PRIVATE_LIBS ${grt_mpi_libs})
grt_add_layer(grt_app_device FOLDER apps/grt-kokkos
  SOURCES grt-kokkos/run_command.cpp
  USES grt_app_host
  PRIVATE_USES grt_run)
add_library(grt-kokkos-device MODULE grt-kokkos/device_session.cpp)
target_link_libraries(grt-kokkos-device PRIVATE grt_app_device grt_run grt_model)
set_target_properties(grt-kokkos-device PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
add_executable(grt-kokkos grt-kokkos/main.cpp)
target_link_libraries(grt-kokkos PRIVATE grt_app_host grt_app_ensemble CLI11::CLI11)
add_dependencies(grt-kokkos grt-kokkos-device)
set_target_properties(grt-kokkos PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
