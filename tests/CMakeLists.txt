# One GoogleTest executable per layer, registered with CTest.
# Long checks carry the CTest label "long"; `make test` runs every label.
# Test code itself is compiled at -O1 (-O0 in the sanitizer build): it only calls into the
# libraries, which keep the build's own level, and a lower level compiles it markedly faster
# (docs/contributing.md; clang with ASan + UBSan takes about 3x longer at -O1 than at -O0).
# GCC 12 reports std::string concatenations and replaced operator new/delete (test_env_alloc)
# falsely as out of bounds or mismatched, depending on what it inlined (GCC bug 105329 and
# relatives); in test code those three warnings are off, since the sanitizer run checks the same
# accesses for real. Product code keeps every warning.
if(TPGX_SANITIZE)
  set(TPGX_TEST_OPT_LEVEL -O0)
else()
  set(TPGX_TEST_OPT_LEVEL -O1)
endif()
set(TPGX_TEST_WARNING_OPTIONS "")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(TPGX_TEST_WARNING_OPTIONS -Wno-array-bounds -Wno-stringop-overflow -Wno-mismatched-new-delete)
endif()
function(tpgx_test_settings name)
  target_compile_options(${name} PRIVATE ${TPGX_TEST_OPT_LEVEL} ${TPGX_TEST_WARNING_OPTIONS})
  target_link_libraries(${name} PRIVATE tpgx_testkit GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    TPGX_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TPGX_DEFAULT_FIXTURES="${TPGX_SHARED_DIR}/fixtures/gegelati"
    TPGX_CLI_PATH="$<TARGET_FILE:tpg-explain>")
endfunction()

# Every test executable reuses one precompiled GoogleTest + JSON header (cmake/precompiled_headers.cmake),
# built by this empty test program with the same settings as the tests (an executable, so that
# its position-independence flags are the tests' own).
add_executable(tpgx_test_pch pch_host.cpp)
tpgx_test_settings(tpgx_test_pch)
tpgx_precompile(tpgx_test_pch EXTRA <gtest/gtest.h>)

function(tpgx_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS})
  tpgx_test_settings(${name})
  tpgx_reuse_precompiled(${name} tpgx_test_pch)
  tpgx_unity(${name} UNITS 1)  # one unit: the other test programs keep the cores busy
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

file(GLOB layer_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${layer_dirs})
  get_filename_component(layer ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT layer IN_LIST TPGX_SKIP_LAYERS)
    add_subdirectory(${dir})
  endif()
endforeach()
