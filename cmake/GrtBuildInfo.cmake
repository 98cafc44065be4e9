# Generates build_info_generated.cpp with the version and the git revision. The revision is
# re-read at every build, and the file only rewritten when it changes, so a commit never
# forces a full rebuild but `grt-kokkos info` never reports a stale revision.
set(GRT_BUILD_INFO_CPP "${CMAKE_BINARY_DIR}/generated/build_info_generated.cpp")
add_custom_target(grt_git_revision
  BYPRODUCTS "${GRT_BUILD_INFO_CPP}"
  COMMAND "${CMAKE_COMMAND}"
    -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DOUTPUT=${GRT_BUILD_INFO_CPP}
    -DVERSION=${PROJECT_VERSION}
    -P "${CMAKE_CURRENT_LIST_DIR}/WriteBuildInfo.cmake"
  COMMENT "Reading git revision"
  VERBATIM)
