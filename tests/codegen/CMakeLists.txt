# The codegen layer's tests (docs/codegen.md): the generated C is compiled with the system's
# compilers into this test's build folder and compared with the engine. gcc and clang are both
# required (scripts/install-deps.sh installs them); the Cortex-M4 build runs when
# arm-none-eabi-gcc is found. test_codegen_long carries the label "long".
if(NOT TARGET tpgx_codegen)
  return()
endif()
find_program(TPGX_TEST_GCC_PATH gcc)
find_program(TPGX_TEST_CLANG_PATH clang)
find_program(TPGX_TEST_ARM_GCC_PATH arm-none-eabi-gcc)
foreach(var TPGX_TEST_GCC_PATH TPGX_TEST_CLANG_PATH TPGX_TEST_ARM_GCC_PATH)
  if(NOT ${var})
    set(${var} "")
  endif()
endforeach()
set(TPGX_CODEGEN_TEST_DEFINITIONS
  TPGX_TEST_GCC="${TPGX_TEST_GCC_PATH}"
  TPGX_TEST_CLANG="${TPGX_TEST_CLANG_PATH}"
  TPGX_TEST_ARM_GCC="${TPGX_TEST_ARM_GCC_PATH}"
  TPGX_TEST_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")

tpgx_add_test(test_codegen SOURCES test_codegen.cpp test_codegen_cli.cpp LIBS tpgx_codegen)
target_compile_definitions(test_codegen PRIVATE ${TPGX_CODEGEN_TEST_DEFINITIONS})
add_dependencies(test_codegen tpg-explain)
tpgx_add_test(test_codegen_long SOURCES test_codegen_long.cpp LIBS tpgx_codegen LABELS long)
target_compile_definitions(test_codegen_long PRIVATE ${TPGX_CODEGEN_TEST_DEFINITIONS})
