cmake_minimum_required(VERSION 3.25)
# C is needed: FindHDF5 compiles a C probe.
project(granflow VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRANFLOW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRANFLOW_TESTS "Build the Catch2 test suite" ON)

include(cmake/Ccache.cmake)
include(cmake/Warnings.cmake)
include(cmake/Sanitizers.cmake)
include(cmake/Dependencies.cmake)
include(cmake/Version.cmake)
include(cmake/TargetArch.cmake)

add_subdirectory(dem)
add_subdirectory(flowrule)
add_subdirectory(shallow)
add_subdirectory(apps)

if(GRANFLOW_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
