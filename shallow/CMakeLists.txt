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
# x86-64-v3 where the building machine runs it (measured 1.05x on `granflow compare`), with
# contraction off: the results are bitwise those of a baseline build (cmake/TargetArch.cmake).
set(GRANFLOW_SHALLOW_ARCH "auto" CACHE STRING "-march for the shallow solver: auto, baseline, or a -march value")
granflow_target_arch(granflow_shallow "${GRANFLOW_SHALLOW_ARCH}" off)
# Value-safe flags that let the face and cell loops vectorise (ShallowModel.cpp): sqrt need not
# set errno (a branch to the library call per face otherwise), and a select may compute both of
# its arms (an unused division by zero raises no trap). Neither changes any result's bits.
target_compile_options(granflow_shallow PRIVATE -fno-math-errno -fno-trapping-math)
