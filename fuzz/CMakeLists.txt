# libFuzzer targets, one per file loader (docs/contributing.md). Built with clang when
# TPGX_FUZZ is ON (`make fuzz` does it in build-fuzz/); a loader may reject input only with
# tpgx::ConfigError, and must never crash, hang or trip a sanitizer.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "TPGX_FUZZ needs clang (libFuzzer); fuzz targets left out "
                  "(configure with -DCMAKE_CXX_COMPILER=clang++)")
  return()
endif()

set(TPGX_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
# The loaders' libraries get coverage instrumentation too, so the fuzzer sees inside them.
foreach(lib tpgx_util tpgx_forest tpgx_tpg tpgx_train tpgx_explain tpgx_ppo)
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${TPGX_FUZZ_FLAGS})
  endif()
endforeach()

add_custom_target(tpgx_fuzzers)
function(tpgx_add_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  foreach(lib ${F_LIBS})
    if(NOT TARGET ${lib})
      message(STATUS "fuzz_${name} left out: ${lib} is not built")
      return()
    endif()
  endforeach()
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${TPGX_FUZZ_FLAGS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${TPGX_FUZZ_FLAGS})
  target_link_libraries(fuzz_${name} PRIVATE tpgx_tpg tpgx_forest tpgx_util ${F_LIBS})
  if(TARGET tpgx_explain)
    target_link_libraries(fuzz_${name} PRIVATE tpgx_explain)
    target_compile_definitions(fuzz_${name} PRIVATE TPGX_FUZZ_HAVE_EXPLAIN=1)
  endif()
  add_dependencies(tpgx_fuzzers fuzz_${name})
endfunction()

tpgx_add_fuzzer(agent_json LIBS tpgx_tpg)
tpgx_add_fuzzer(train_params LIBS tpgx_tpg)
tpgx_add_fuzzer(forest_config LIBS tpgx_forest)
tpgx_add_fuzzer(gegelati_dot LIBS tpgx_tpg)
tpgx_add_fuzzer(observation_csv LIBS tpgx_util)
tpgx_add_fuzzer(trace_json LIBS tpgx_explain)
