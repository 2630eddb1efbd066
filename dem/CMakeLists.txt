# dem: discrete-element engine (spheres so far), chute protocols and observables. Pure computation.
add_library(granflow_dem
  src/BlockAverage.cpp
  src/Bodies.cpp
  src/Chute.cpp
  src/ChuteProtocols.cpp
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
