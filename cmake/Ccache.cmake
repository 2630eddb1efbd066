# Use ccache when it is installed: CI rebuilds from a clean clone.
find_program(GRANFLOW_CCACHE ccache)
if(GRANFLOW_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${GRANFLOW_CCACHE}")
  set(CMAKE_C_COMPILER_LAUNCHER "${GRANFLOW_CCACHE}")
endif()
