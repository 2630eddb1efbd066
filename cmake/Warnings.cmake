# Warnings are errors for every granflow target (not for third-party headers, which are
# included as SYSTEM by their imported targets).
add_library(granflow_warnings INTERFACE)
target_compile_options(granflow_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual
  -Wdouble-promotion -Wimplicit-fallthrough -Werror)
# GCC 12 reports false -Wrestrict positives inside libstdc++ for `"literal" + std::string`
# at -O2 and above (GCC bug 105651, fixed in GCC 13); they are not our code's.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(granflow_warnings INTERFACE -Wno-restrict)
endif()
# With -fsanitize=address GCC 12 reports false -Wmaybe-uninitialized inside libstdc++'s
# <regex>/<functional> (GCC bug 105562); the Release build keeps the warning as an error.
if(GRANFLOW_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(granflow_warnings INTERFACE -Wno-maybe-uninitialized)
endif()
