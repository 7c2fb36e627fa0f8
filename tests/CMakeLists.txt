# One GoogleTest executable per layer, registered with CTest.
# Long checks carry the CTest label "long"; `make test` runs every label.
function(tpgx_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} tpgx_testkit GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    TPGX_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TPGX_DEFAULT_FIXTURES="${TPGX_SHARED_DIR}/fixtures/gegelati"
    TPGX_CLI_PATH="$<TARGET_FILE:tpg-explain>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

file(GLOB layer_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${layer_dirs})
  get_filename_component(layer ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT layer IN_LIST TPGX_SKIP_LAYERS)
    add_subdirectory(${dir})
  endif()
endforeach()
