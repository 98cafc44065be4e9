# Generates build_info_generated.cpp with the version, the Kokkos it is built against (version and
# backends, so that `grt-kokkos info` can say them without starting Kokkos) and the git revision. The revision is
# re-read at every build, and the file only rewritten when it changes, so a commit never
# forces a full rebuild but `grt-kokkos info` never reports a stale revision.
set(grt_kokkos_backends "")
foreach(backend Serial OpenMP Threads Cuda HIP SYCL)
  string(TOUPPER "${backend}" device)
  if(device IN_LIST Kokkos_DEVICES)
    list(APPEND grt_kokkos_backends "${backend}")
  endif()
endforeach()
list(JOIN grt_kokkos_backends ", " grt_kokkos_backends)
# Kokkos 3 spells its version 3.4.01; say 3.4.1 as Kokkos 4 does.
string(REGEX MATCHALL "[0-9]+" grt_kokkos_version_parts "${Kokkos_VERSION}")
list(TRANSFORM grt_kokkos_version_parts REPLACE "^0+([0-9])" "\\1")
list(JOIN grt_kokkos_version_parts "." grt_kokkos_version)
set(GRT_BUILD_INFO_CPP "${CMAKE_BINARY_DIR}/generated/build_info_generated.cpp")
add_custom_target(grt_git_revision
  BYPRODUCTS "${GRT_BUILD_INFO_CPP}"
  COMMAND "${CMAKE_COMMAND}"
    -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DOUTPUT=${GRT_BUILD_INFO_CPP}
    -DVERSION=${PROJECT_VERSION}
    -DKOKKOS_VERSION=${grt_kokkos_version}
    "-DKOKKOS_BACKENDS=${grt_kokkos_backends}"
    -P "${CMAKE_CURRENT_LIST_DIR}/WriteBuildInfo.cmake"
  COMMENT "Reading git revision"
  VERBATIM)
