# Unity builds (CMake UNITY_BUILD): a target's files are compiled BATCH at a time as one
# translation unit, so that the headers they share are parsed, and their inline code (CLI11's,
# nlohmann/json's) instantiated and optimised, once per batch instead of once per file. Measured
# in docs/contributing.md ("Build time"); only the targets where it paid use it. Files merged
# into one unit must not define the same file-local names (anonymous namespaces, `static`).
option(TPGX_UNITY "Compile the command (and the targets listed in cmake/unity.cmake) as unity batches" ON)
message(STATUS "tpg-explain: unity builds ${TPGX_UNITY}")

# Makes `target` a unity build of BATCH files per unit (when TPGX_UNITY is on).
function(tpgx_unity target)
  cmake_parse_arguments(U "" "BATCH" "" ${ARGN})
  if(TPGX_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE BATCH
                                               UNITY_BUILD_BATCH_SIZE ${U_BATCH})
  endif()
endfunction()
