# The Catch2 (v2) test suite: physics and numbers, not timings.
add_executable(granflow_tests
  test_beta_sigmoid.cpp
  test_calibration.cpp
  test_friction_law.cpp
  test_froude_law.cpp
  test_hstop_curve.cpp
  test_statistics.cpp)
target_link_libraries(granflow_tests PRIVATE granflow::flowrule Catch2::Catch2WithMain granflow_warnings)
include(Catch)
catch_discover_tests(granflow_tests)
