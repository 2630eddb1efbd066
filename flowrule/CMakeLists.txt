# flowrule: fits of the flow rule (Eqs. 1, 2, 4, 9) and the basal friction laws (Eq. 7,
# Pouliquen & Forterre 2002). Pure computation: no files, no printing.
add_library(granflow_flowrule
  src/BetaSigmoid.cpp
  src/Calibration.cpp
  src/CalibrationSampler.cpp
  src/CampaignFit.cpp
  src/FrictionLaw.cpp
  src/FroudeLaw.cpp
  src/HstopCurve.cpp
  src/LeastSquares.cpp
  src/PjfrLaw.cpp
  src/Statistics.cpp)
add_library(granflow::flowrule ALIAS granflow_flowrule)
target_include_directories(granflow_flowrule PUBLIC include)
target_link_libraries(granflow_flowrule PUBLIC Eigen3::Eigen PRIVATE granflow_warnings)
