# Unity builds (CMake UNITY_BUILD): a target's files are compiled as a few translation units that
# each #include a batch of them, so that the headers they share are parsed, and the inline code
# of CLI11, nlohmann/json and the standard library instantiated and optimised, once per batch
# instead of once per file. Measured in docs/contributing.md ("Build time"). Files merged into one
# unit must not define the same file-local names (anonymous namespaces, `static`), nor leave a
# `using namespace` or a macro behind for the files after them; a file that must stay alone is
# marked SKIP_UNITY_BUILD_INCLUSION (files with their own COMPILE_OPTIONS stay alone anyway).
option(TPGX_UNITY "Compile the libraries, the command and the multi-file tests as unity batches" ON)
message(STATUS "tpg-explain: unity builds ${TPGX_UNITY}")

# Makes `target` a unity build of UNITS batches (default 2, so that both cores of a 2-core
# machine work on a library while the libraries above it wait for it; a single unit for fewer
# than 6 files). Call it after the target's last target_sources().
function(tpgx_unity target)
  cmake_parse_arguments(U "" "UNITS" "" ${ARGN})
  if(NOT TPGX_UNITY)
    return()
  endif()
  if(NOT U_UNITS)
    set(U_UNITS 2)
  endif()
  get_target_property(sources ${target} SOURCES)
  list(FILTER sources INCLUDE REGEX "\\.(cpp|cxx)$")
  list(LENGTH sources n)
  if(n LESS 2)
    return()
  endif()
  if(n LESS 6)
    set(U_UNITS 1)
  endif()
  math(EXPR batch "(${n} + ${U_UNITS} - 1) / ${U_UNITS}")
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE BATCH
                                             UNITY_BUILD_BATCH_SIZE ${batch})
endfunction()
