# Warnings are errors for every granflow target (not for third-party headers, which are
# included as SYSTEM by their imported targets).
add_library(granflow_warnings INTERFACE)
target_compile_options(granflow_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wnull-dereference
  -Wdouble-promotion -Wimplicit-fallthrough -Werror)
