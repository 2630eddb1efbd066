# Every dependency comes from a Debian 12 package (scripts/install-deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# libsundials-dev pulls in the MPI build of HDF5 too: ask for the serial one.
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 REQUIRED COMPONENTS C)

find_package(SUNDIALS 6.4 REQUIRED)

find_package(PkgConfig REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# Rasters and vector files of 2-D runs on real terrain (Debian libgdal-dev).
find_package(GDAL 3.6 REQUIRED)

if(GRANFLOW_TESTS)
  find_package(Catch2 2.13 REQUIRED)
endif()

# Debian's python3 (with python3-matplotlib) draws figures; a pyenv python on PATH usually
# lacks matplotlib, so prefer /usr/bin/python3. GRANFLOW_PYTHON overrides at run time.
find_program(GRANFLOW_PYTHON_EXECUTABLE NAMES python3 HINTS /usr/bin NO_DEFAULT_PATH)
if(NOT GRANFLOW_PYTHON_EXECUTABLE)
  find_program(GRANFLOW_PYTHON_EXECUTABLE NAMES python3)
endif()

# MPI (OpenMPI from libopenmpi-dev) runs a campaign on many ranks; granflow builds and runs
# without it. AUTO: use it when found; ON: require it; OFF: never.
set(GRANFLOW_MPI AUTO CACHE STRING "Build the MPI campaign scheduler (AUTO, ON, OFF)")
set_property(CACHE GRANFLOW_MPI PROPERTY STRINGS AUTO ON OFF)
set(GRANFLOW_HAVE_MPI OFF)
if(GRANFLOW_MPI STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS C)
  set(GRANFLOW_HAVE_MPI ON)
elseif(GRANFLOW_MPI STREQUAL "AUTO")
  find_package(MPI QUIET COMPONENTS C)
  set(GRANFLOW_HAVE_MPI ${MPI_C_FOUND})
elseif(NOT GRANFLOW_MPI STREQUAL "OFF")
  message(FATAL_ERROR "GRANFLOW_MPI must be AUTO, ON or OFF, not '${GRANFLOW_MPI}'")
endif()
find_program(GRANFLOW_MPIRUN_EXECUTABLE NAMES mpirun mpiexec)
message(STATUS "granflow: MPI campaigns ${GRANFLOW_HAVE_MPI}")
