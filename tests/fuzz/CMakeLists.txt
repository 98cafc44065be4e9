# The fuzz targets of the readers (docs/fuzzing.md), one LLVMFuzzerTestOneInput per reader, built
# two ways: with libFuzzer as fuzz_<target> (GRT_BUILD_FUZZERS, clang; the `fuzz` preset), and
# with replay_main.cpp as replay_<target> (GRT_BUILD_TESTS, any compiler). Either way CTest
# feeds the target every file of corpus/<target> (the seeds and every input that made a crash, so
# that what a campaign found stays fixed) and of the folders of inputs the project ships.
set(GRT_FUZZ_CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/corpus")
if(GRT_BUILD_FUZZERS)
  add_custom_target(fuzzers)
endif()

# grt_add_fuzz_target(<target> LIBRARIES <host-only layers> [INPUTS <folders of the source tree>]
#                     [HDF5_MUTATOR]): fuzz_<target>.cpp, linked with the layers given, fed corpus/<target>
# and the INPUTS folders; HDF5_MUTATOR: libFuzzer mutates its inputs as HDF5 files (hdf5_mutator.cpp).
function(grt_add_fuzz_target target)
  cmake_parse_arguments(F "HDF5_MUTATOR" "" "LIBRARIES;INPUTS" ${ARGN})
  set(corpus "${GRT_FUZZ_CORPUS}/${target}")
  foreach(folder IN LISTS F_INPUTS)
    list(APPEND corpus "${PROJECT_SOURCE_DIR}/${folder}")
  endforeach()
  set(programs "")
  if(GRT_BUILD_TESTS)
    add_executable(replay_${target} fuzz_${target}.cpp replay_main.cpp)
    set(replay_command replay_${target} ${corpus})
    list(APPEND programs replay_${target})
  endif()
  if(GRT_BUILD_FUZZERS)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzzers fuzz_${target})
    if(F_HDF5_MUTATOR)
      find_package(HDF5 REQUIRED COMPONENTS C)
      target_sources(fuzz_${target} PRIVATE hdf5_mutator.cpp)
      target_link_libraries(fuzz_${target} PRIVATE HDF5::HDF5)
    endif()
    # -runs=0: run every input of the corpus once, fuzz nothing.
    set(replay_command fuzz_${target} -runs=0 ${corpus})
    list(APPEND programs fuzz_${target})
  endif()
  foreach(program IN LISTS programs)
    target_link_libraries(${program} PRIVATE ${F_LIBRARIES})
    target_include_directories(${program} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  endforeach()
  add_test(NAME fuzz_corpus.${target} COMMAND ${replay_command})
  set_tests_properties(fuzz_corpus.${target} PROPERTIES TIMEOUT 120)
endfunction()

grt_add_fuzz_target(scene_toml LIBRARIES grt_scene INPUTS scenes scenes/scale-series)
grt_add_fuzz_target(scene_set LIBRARIES grt_scene)
grt_add_fuzz_target(snapshot LIBRARIES grt_io grt_scene HDF5_MUTATOR)
grt_add_fuzz_target(output LIBRARIES grt_app_ensemble grt_app_host grt_io grt_scene HDF5_MUTATOR)
