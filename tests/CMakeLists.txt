# The Catch2 (v2) test suite: physics and numbers, not timings.
add_executable(granflow_tests
  test_beta_sigmoid.cpp
  test_calibration.cpp
  test_calibration_io.cpp
  test_calibration_sampler.cpp
  test_campaign.cpp
  test_cli.cpp
  test_compare_cli.cpp
  test_contract_tables.cpp
  test_dem_checkpoint.cpp
  test_checkpoint_engine.cpp
  test_dem_clumps.cpp
  test_dem_contact.cpp
  test_dem_observables.cpp
  test_part_balance.cpp
  test_protocols_cli.cpp
  test_raster_surface.cpp
  test_rod_shape.cpp
  test_friction_law.cpp
  test_geo_raster.cpp
  test_froude_law.cpp
  test_hstop_curve.cpp
  test_hstop_verdict.cpp
  test_interrupt.cpp
  test_lammps_deck.cpp
  test_malformed_corpus.cpp
  test_output_layouts.cpp
  test_output_stage.cpp
  test_runout_2d_cli.cpp
  test_runout_cli.cpp
  test_scene.cpp
  test_shallow_active_range.cpp
  test_shallow_2d_cap.cpp
  test_shallow_2d_conservation.cpp
  test_shallow_2d_plane.cpp
  test_shallow_2d_rest.cpp
  test_shallow_analytic.cpp
  test_shallow_extreme.cpp
  test_shallow_rest.cpp
  test_statistics.cpp
  test_terrain_cli.cpp
  test_protocol_checkpoints.cpp)
target_link_libraries(granflow_tests PRIVATE granflow_app granflow::dem granflow::shallow granflow::flowrule Catch2::Catch2WithMain GDAL::GDAL granflow_warnings)
target_include_directories(granflow_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(granflow_tests PRIVATE
  GRANFLOW_BINARY="$<TARGET_FILE:granflow>"
  GRANFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRANFLOW_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  GRANFLOW_PYTHON="${GRANFLOW_PYTHON_EXECUTABLE}")
if(GRANFLOW_HAVE_MPI AND GRANFLOW_MPIRUN_EXECUTABLE)
  target_compile_definitions(granflow_tests PRIVATE GRANFLOW_TEST_MPIRUN="${GRANFLOW_MPIRUN_EXECUTABLE}")
endif()
add_dependencies(granflow_tests granflow)
include(Catch)
# libgomp's threads spin while they wait; on a machine where another process holds a core (a CI
# host shared with other jobs, a campaign beside the suite) a 2-D shallow test then ran 70 s
# instead of 1.3 s. Passive waits cost ~5 % on idle cores (README › In two dimensions).
catch_discover_tests(granflow_tests PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")
# ctest splits discovered names at ';' (a CMake list separator), and the halves match no
# test case, so such a test would silently never run: refuse the name instead.
add_test(NAME "test case names contain no semicolon"
         COMMAND sh -c "! '$<TARGET_FILE:granflow_tests>' --list-test-names-only | grep ';'")
