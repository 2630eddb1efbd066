# dem: discrete-element engine (spheres so far). Pure computation.
add_library(granflow_dem
  src/Chute.cpp
  src/DemEngine.cpp
  src/NeighborList.cpp
  src/Particles.cpp)
add_library(granflow::dem ALIAS granflow_dem)
target_include_directories(granflow_dem PUBLIC include)
target_link_libraries(granflow_dem PUBLIC OpenMP::OpenMP_CXX PRIVATE granflow_warnings)
