# Precompiled third-party headers, where they pay (measured with GCC 12: docs/contributing.md):
# the test programs share one precompiled GoogleTest + JSON header. The libraries and the command
# have none: there the optimiser, not the parser, takes the time (CLI11's inline code is compiled
# again in every command file), and a precompiled header per target cost about what it saved,
# while forcing CLI11 and JSON into files that did not use them. Clang parses these headers
# quickly enough that a precompiled header did not pay in the sanitizer build, so the default is
# on for GCC only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(tpgx_pch_default ON)
else()
  set(tpgx_pch_default OFF)
endif()
option(TPGX_PCH "Precompile GoogleTest and nlohmann/json for the test programs" ${tpgx_pch_default})
message(STATUS "tpg-explain: precompiled headers ${TPGX_PCH}")

# The standard and JSON headers nearly every file uses.
set(TPGX_PCH_HEADERS <nlohmann/json.hpp> <string> <vector> <cstdint> <stdexcept> <filesystem>)

# Gives `target` its own precompiled header: the EXTRA headers, then TPGX_PCH_HEADERS.
function(tpgx_precompile target)
  cmake_parse_arguments(P "" "" "EXTRA" ${ARGN})
  if(TPGX_PCH)
    target_precompile_headers(${target} PRIVATE ${P_EXTRA} ${TPGX_PCH_HEADERS})
  endif()
endfunction()

# Makes `target` use the precompiled header of `host`, built with the same options and
# definitions (GCC refuses a mismatched one with -Winvalid-pch, an error under -Werror).
function(tpgx_reuse_precompiled target host)
  if(TPGX_PCH)
    target_precompile_headers(${target} REUSE_FROM ${host})
  endif()
endfunction()
