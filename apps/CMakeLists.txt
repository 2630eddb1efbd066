# apps/: the shell around the libraries. granflow_app is the one internal library for
# scenes, file formats, progress, MPI and figures that every subcommand and test shares.
add_library(granflow_app STATIC
  lib/src/CalibrationIO.cpp
  lib/src/CalibrationReport.cpp
  lib/src/CompareStudy.cpp
  lib/src/CompareStudy2D.cpp
  lib/src/ContractTables.cpp
  lib/src/CsvTable.cpp
  lib/src/DemCheckpoint.cpp
  lib/src/SteadyCheckpoint.cpp
  lib/src/SteadyRun.cpp
  lib/src/HstopRun.cpp
  lib/src/DemRun.cpp
  lib/src/FitReport.cpp
  lib/src/CampaignPlan.cpp
  lib/src/Campaign.cpp
  lib/src/CampaignExecution.cpp
  lib/src/MpiWorld.cpp
  lib/src/Interrupt.cpp
  lib/src/CommandLog.cpp
  lib/src/HstopCheckpoint.cpp
  lib/src/CheckpointEngine.cpp
  lib/src/DemScene.cpp
  lib/src/FidelityPresets.cpp
  lib/src/RunCost.cpp
  lib/src/DemSnapshots.cpp
  lib/src/FileDigest.cpp
  lib/src/Figures.cpp
  lib/src/GeoRaster.cpp
  lib/src/Hdf5File.cpp
  lib/src/LammpsDeck.cpp
  lib/src/OutputLayout.cpp
  lib/src/OutputStage.cpp
  lib/src/Progress.cpp
  lib/src/RunRecord.cpp
  lib/src/Runout2D.cpp
  lib/src/RunoutScenario.cpp
  lib/src/Scene.cpp
  lib/src/SceneSchema.cpp
  lib/src/Subprocess.cpp
  lib/src/Terrain.cpp
  lib/src/TerrainMaps.cpp
  "${GRANFLOW_VERSION_CPP}")
add_dependencies(granflow_app granflow_version_stamp)
target_include_directories(granflow_app PUBLIC lib/include)
target_include_directories(granflow_app SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(granflow_app PRIVATE
  GRANFLOW_PYTHON_DEFAULT="${GRANFLOW_PYTHON_EXECUTABLE}"
  GRANFLOW_FIGURE_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts/figures")
target_link_libraries(granflow_app
  PUBLIC granflow::flowrule granflow::shallow granflow::dem tomlplusplus::tomlplusplus
  PRIVATE ${HDF5_C_LIBRARIES} GDAL::GDAL OpenMP::OpenMP_CXX granflow_warnings)

if(GRANFLOW_HAVE_MPI)
  # Only MpiWorld.cpp calls MPI; the rest of granflow does not see mpi.h.
  set_source_files_properties(lib/src/MpiWorld.cpp PROPERTIES COMPILE_DEFINITIONS GRANFLOW_HAVE_MPI)
  target_link_libraries(granflow_app PRIVATE MPI::MPI_C)
endif()

add_executable(granflow
  granflow/main.cpp
  granflow/BenchDem.cpp
  granflow/BenchShallow.cpp
  granflow/BenchShallow2D.cpp
  granflow/BenchSteady.cpp
  granflow/CalibrationCommand.cpp
  granflow/CampaignCommand.cpp
  granflow/CompareCommand.cpp
  granflow/DemCommand.cpp
  granflow/FitCommand.cpp
  granflow/HstopCommand.cpp
  granflow/SteadyCommand.cpp
  granflow/FrictionCommand.cpp
  granflow/KeysCommand.cpp
  granflow/LayoutsCommand.cpp
  granflow/RunoutCommand.cpp
  granflow/SynthCommand.cpp)
target_link_libraries(granflow PRIVATE granflow_app CLI11::CLI11 granflow_warnings)
