# The code version recorded in every output file: `git describe --always --dirty`, refreshed
# at every build (not only at configure time) by cmake/WriteVersion.cmake.
find_package(Git QUIET)
set(GRANFLOW_VERSION_CPP "${PROJECT_BINARY_DIR}/generated/Version.cpp")
add_custom_target(granflow_version_stamp
  COMMAND "${CMAKE_COMMAND}"
          -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DFALLBACK=v${PROJECT_VERSION}
          -DOUTPUT=${GRANFLOW_VERSION_CPP}
          -P "${PROJECT_SOURCE_DIR}/cmake/WriteVersion.cmake"
  BYPRODUCTS "${GRANFLOW_VERSION_CPP}"
  COMMENT "Stamping git describe into Version.cpp")
