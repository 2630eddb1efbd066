# granflow_target_arch(TARGET SETTING CONTRACT): compiles TARGET for the -march that SETTING
# names: "auto" (x86-64-v3, AVX2 + FMA, when the building machine runs it, else the
# distribution's baseline), "baseline" (a binary for any x86-64), or any -march value.
# CONTRACT is the -ffp-contract mode: "fast" lets the compiler fuse a * b + c into an FMA
# (the DEM pair loop, measured 1.13x); "off" keeps every result bitwise that of a baseline
# build (the shallow solver, whose tables are compared digit for digit across machines).
include(CheckCXXSourceRuns)

function(granflow_target_arch target setting contract)
  set(arch "${setting}")
  if(arch STREQUAL "auto")
    if(NOT DEFINED GRANFLOW_HOST_HAS_X86_64_V3)
      set(CMAKE_REQUIRED_FLAGS "-march=x86-64-v3")
      check_cxx_source_runs("int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }"
                            GRANFLOW_HOST_HAS_X86_64_V3)
      unset(CMAKE_REQUIRED_FLAGS)
    endif()
    set(arch "")
    if(GRANFLOW_HOST_HAS_X86_64_V3)
      set(arch "x86-64-v3")
    endif()
  elseif(arch STREQUAL "baseline")
    set(arch "")
  endif()
  if(arch)
    target_compile_options(${target} PRIVATE -march=${arch} -ffp-contract=${contract})
  else()
    set(arch "the compiler's baseline")
  endif()
  message(STATUS "granflow: ${target} compiled for ${arch} (${setting})")
endfunction()
