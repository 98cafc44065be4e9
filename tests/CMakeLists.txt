find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per area keeps rebuilds small; all share the Kokkos-initialising main.
add_library(grt_test_main STATIC test_main.cpp)
target_link_libraries(grt_test_main PUBLIC grt_model grt_run grt_app_host grt_app_device GTest::gtest)
target_include_directories(grt_test_main PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")

# Two OpenMP threads bound to two cores, as on the CI machine.
set(GRT_TEST_ENVIRONMENT OMP_NUM_THREADS=2 OMP_PROC_BIND=spread OMP_PLACES=cores)

function(grt_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE grt_test_main)
  gtest_discover_tests(${name}
    PROPERTIES ENVIRONMENT "${GRT_TEST_ENVIRONMENT}"
    DISCOVERY_TIMEOUT 60
    DISCOVERY_MODE PRE_TEST)
endfunction()

grt_add_test(test_harness test_harness.cpp test_reductions.cpp test_progress.cpp)
grt_add_test(test_solver test_grain_placement.cpp test_simulation.cpp test_contact_problem.cpp)
grt_add_test(test_kernels test_cell_binning.cpp test_node_grid.cpp test_closing_speed.cpp)
grt_add_test(test_analysis test_analysis.cpp test_cadence.cpp test_onset.cpp)
grt_add_test(test_ensemble test_ensemble.cpp)
# The summary's test edits an output file through the HDF5 wrapper of solver/io.
target_link_libraries(test_ensemble PRIVATE grt_app_ensemble HDF5::HDF5)
grt_add_test(test_scene test_scene.cpp test_scene_files.cpp)
# The shipped scenes and docs/scenes.md are read from the source tree.
target_compile_definitions(test_scene PRIVATE GRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
grt_add_test(test_smoothing test_smoothing.cpp)
grt_add_test(test_contacts test_contact_detection.cpp test_contact_colouring.cpp test_contact_projection.cpp)
grt_add_test(test_pressure test_stencil.cpp test_stencil_transfer.cpp test_pressure_system.cpp test_pressure_solver.cpp)
# The reference solutions are direct sparse solves (Eigen), in a host-only library: in a CUDA
# build Eigen never passes through nvcc.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(grt_test_sparse_cholesky STATIC sparse_cholesky.cpp)
target_link_libraries(grt_test_sparse_cholesky PRIVATE grt::options Eigen3::Eigen)
target_link_libraries(test_pressure PRIVATE grt_test_sparse_cholesky)

# Output files are also checked by an independent reader (h5py); those checks skip without it.
set(GRT_TEST_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python 3 with numpy and h5py for the output tests")
grt_add_test(test_output test_output.cpp test_analyze.cpp test_snapshot_checks.cpp test_scene_run.cpp)
# The tests read and corrupt files through the HDF5 wrapper of solver/io and the HDF5 C API.
find_package(HDF5 REQUIRED COMPONENTS C)
target_link_libraries(test_output PRIVATE HDF5::HDF5)
target_compile_definitions(test_output PRIVATE GRT_TEST_PYTHON="${GRT_TEST_PYTHON}"
                                               GRT_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
grt_add_test(test_physics test_physics_checks.cpp)
grt_add_test(test_friction test_friction.cpp)
grt_add_test(test_stability test_stability.cpp)

# The program as a user meets it (tests/cli_check.py): exit codes, paths checked before any work,
# SIGKILL during the packing and the run; and a tiny run whose output the ParaView readers
# (tests/paraview_check.py, skipped without pvpython) and docs/output-format.md are checked against.
foreach(mode usage paths kills)
  add_test(NAME cli_${mode} COMMAND ${GRT_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli_check.py ${mode}
                                    $<TARGET_FILE:grt-kokkos>)
  set_tests_properties(cli_${mode} PROPERTIES ENVIRONMENT "${GRT_TEST_ENVIRONMENT}")
endforeach()
set(GRT_TINY_RUN "${CMAKE_CURRENT_BINARY_DIR}/tiny-run")
add_test(NAME tiny_run COMMAND ${GRT_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli_check.py tiny-run
                               $<TARGET_FILE:grt-kokkos> ${GRT_TINY_RUN})
set_tests_properties(tiny_run PROPERTIES ENVIRONMENT "${GRT_TEST_ENVIRONMENT}" FIXTURES_SETUP tiny_run)
add_test(NAME paraview_readers COMMAND ${GRT_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/paraview_check.py
                                       ${GRT_TINY_RUN}/run.xmf)
set_tests_properties(paraview_readers PROPERTIES FIXTURES_REQUIRED tiny_run SKIP_RETURN_CODE 77)
add_test(NAME output_docs COMMAND ${GRT_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_output_docs.py
                                  ${PROJECT_SOURCE_DIR}/docs/output-format.md ${GRT_TINY_RUN}/run.h5)
set_tests_properties(output_docs PROPERTIES FIXTURES_REQUIRED tiny_run)

# The command line on a machine without a usable device: which commands start Kokkos.
foreach(case kokkos_fails help_version_analyze info_without_device run_without_device)
  add_test(NAME cli.${case} COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli_without_device.sh" ${case}
                                    $<TARGET_FILE:grt-kokkos>)
  set_tests_properties(cli.${case} PROPERTIES ENVIRONMENT "${GRT_TEST_ENVIRONMENT}")
endforeach()

# The ensemble command (tests/ensemble_check.py): over 2 MPI ranks with FindMPI's launcher (skipped,
# status 77, only in a build without MPI), and in one process.
if(GRT_HAVE_MPI)
  set(GRT_TEST_MPIEXEC ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS})
else()
  set(GRT_TEST_MPIEXEC none)
endif()
add_test(NAME ensemble_mpi COMMAND ${GRT_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/ensemble_check.py mpi
                                   $<TARGET_FILE:grt-kokkos> ${CMAKE_CURRENT_BINARY_DIR}/ensemble-mpi ${GRT_TEST_MPIEXEC})
add_test(NAME ensemble_sequential COMMAND ${GRT_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/ensemble_check.py sequential
                                          $<TARGET_FILE:grt-kokkos> ${CMAKE_CURRENT_BINARY_DIR}/ensemble-sequential)
set_tests_properties(ensemble_mpi PROPERTIES ENVIRONMENT "${GRT_TEST_ENVIRONMENT}" SKIP_RETURN_CODE 77)
set_tests_properties(ensemble_sequential PROPERTIES ENVIRONMENT "${GRT_TEST_ENVIRONMENT}")

# scripts/collapse_report.py on a summary with one size off the others' band at known times.
add_test(NAME collapse_report COMMAND ${GRT_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/collapse_report_check.py
                                      ${CMAKE_CURRENT_BINARY_DIR}/collapse-report)

# scripts/movie.py (tests/movie_check.py): GIFs of a synthetic run and of the tiny run with its
# grains, an MP4 where ffmpeg is installed, and the files it refuses.
add_test(NAME movie COMMAND ${GRT_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/movie_check.py
                            ${CMAKE_CURRENT_BINARY_DIR}/movie ${GRT_TINY_RUN}/run.h5)
set_tests_properties(movie PROPERTIES FIXTURES_REQUIRED tiny_run)

# Every command line of README.md and docs/*.md runs as written, or, where that is too expensive
# (tests/docs_commands.py's allow-list), is accepted by its program's --help.
add_test(NAME docs_commands COMMAND ${GRT_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs_commands.py
                                    ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(docs_commands PROPERTIES ENVIRONMENT "${GRT_TEST_ENVIRONMENT}")

# The readers' fuzz targets, each fed its corpus (tests/fuzz/corpus, docs/fuzzing.md).
add_subdirectory(fuzz)
