# dem: discrete-element engine (spheres so far), chute protocols and observables. Pure computation.
add_library(granflow_dem
  src/BlockAverage.cpp
  src/Bodies.cpp
  src/Chute.cpp
  src/ChuteProtocols.cpp
  src/ChuteRun.cpp
  src/DemEngine.cpp
  src/LayerProfiles.cpp
  src/NeighborList.cpp
  src/Orientation.cpp
  src/Particles.cpp
  src/RigidRotation.cpp
  src/RodShape.cpp
  src/SteadyStateTest.cpp)
add_library(granflow::dem ALIAS granflow_dem)
target_include_directories(granflow_dem PUBLIC include)
target_link_libraries(granflow_dem PUBLIC OpenMP::OpenMP_CXX PRIVATE granflow_warnings)

# The pair loop is bound by the latency of one contact's chain of multiplies, adds, a square
# root and divisions: FMA shortens it (measured 1.13x on the H = 20 d chute, README). By default
# the engine is compiled for x86-64-v3 (AVX2 + FMA) when the building machine runs it, else for
# the distribution's baseline. GRANFLOW_DEM_ARCH overrides: a -march value (native, x86-64-v3)
# or "baseline" (a binary for any x86-64). Only dem/ gets it (Eigen, elsewhere, warns under AVX).
set(GRANFLOW_DEM_ARCH "auto" CACHE STRING "-march for the DEM engine: auto, baseline, or a -march value")
set(_dem_arch "${GRANFLOW_DEM_ARCH}")
if(_dem_arch STREQUAL "auto")
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
  check_cxx_source_runs("int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }"
                        GRANFLOW_HOST_HAS_X86_64_V3)
  unset(CMAKE_REQUIRED_FLAGS)
  set(_dem_arch "")
  if(GRANFLOW_HOST_HAS_X86_64_V3)
    set(_dem_arch "x86-64-v3")
  endif()
elseif(_dem_arch STREQUAL "baseline")
  set(_dem_arch "")
endif()
if(_dem_arch)
  target_compile_options(granflow_dem PRIVATE -march=${_dem_arch} -ffp-contract=fast)
endif()
if(NOT _dem_arch)
  set(_dem_arch "the compiler's baseline")
endif()
message(STATUS "granflow: DEM engine compiled for ${_dem_arch} (GRANFLOW_DEM_ARCH=${GRANFLOW_DEM_ARCH})")
