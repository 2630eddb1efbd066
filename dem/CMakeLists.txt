# dem: discrete-element engine (spheres so far), chute protocols and observables. Pure computation.
add_library(granflow_dem
  src/BlockAverage.cpp
  src/ContactBatch.cpp
  src/Bodies.cpp
  src/BodyKicks.cpp
  src/Chute.cpp
  src/ChuteProtocols.cpp
  src/ChuteRun.cpp
  src/DemEngine.cpp
  src/LayerProfiles.cpp
  src/ListDisplacement.cpp
  src/NearPairs.cpp
  src/NeighborList.cpp
  src/Orientation.cpp
  src/Particles.cpp
  src/RigidRotation.cpp
  src/RodShape.cpp
  src/SpatialOrder.cpp
  src/SphereKicks.cpp
  src/SteadyStateTest.cpp)
add_library(granflow::dem ALIAS granflow_dem)
target_include_directories(granflow_dem PUBLIC include)
target_link_libraries(granflow_dem PUBLIC OpenMP::OpenMP_CXX PRIVATE granflow_warnings)

# The pair loop is bound by the latency of one contact's chain of multiplies, adds, a square
# root and divisions: FMA shortens it (measured 1.13x on the H = 20 d chute, README). By default
# the engine is compiled for x86-64-v3 (AVX2 + FMA) when the building machine runs it, else for
# the distribution's baseline. GRANFLOW_DEM_ARCH overrides: a -march value (native, x86-64-v3)
# or "baseline" (a binary for any x86-64). dem/ and shallow/ get it (Eigen, in flowrule, warns under AVX).
set(GRANFLOW_DEM_ARCH "auto" CACHE STRING "-march for the DEM engine: auto, baseline, or a -march value")
granflow_target_arch(granflow_dem "${GRANFLOW_DEM_ARCH}" fast)
# The rigid rotation runs across bodies in vector registers (RigidRotation.cpp): without errno
# and trap semantics a square root vectorises (neither changes a result's bits).
set_source_files_properties(src/RigidRotation.cpp src/Bodies.cpp src/ContactBatch.cpp src/SphereKicks.cpp src/BodyKicks.cpp src/ListDisplacement.cpp src/NearPairs.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
