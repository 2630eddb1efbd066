# shallow: finite-volume shallow granular flow (paper Eqs. 5-6) integrated with SUNDIALS.
# Pure computation; basal friction only through flowrule::FrictionLaw.
add_library(granflow_shallow
  src/Diagnostics.cpp
  src/EllipticCap.cpp
  src/ErkIntegrator.cpp
  src/ErkIntegrator2D.cpp
  src/FastVectorOps.cpp
  src/HllFlux.cpp
  src/RegularisedIntegrators.cpp
  src/PathLine.cpp
  src/RasterSurface.cpp
  src/Release.cpp
  src/RunoutSimulation.cpp
  src/RunoutSimulation2D.cpp
  src/RusanovFlux.cpp
  src/ShallowModel.cpp
  src/ShallowModel2D.cpp
  src/Surface.cpp
  src/TimeIntegrator.cpp
  src/Topography.cpp)
add_library(granflow::shallow ALIAS granflow_shallow)
target_include_directories(granflow_shallow PUBLIC include)
target_link_libraries(granflow_shallow
  PUBLIC granflow::flowrule OpenMP::OpenMP_CXX
  PRIVATE SUNDIALS::arkode_shared SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::nvecopenmp_shared granflow_warnings)
