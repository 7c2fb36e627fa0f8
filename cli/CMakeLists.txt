# cli/ wires the layers together into the tpg-explain command.
file(GLOB TPGX_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# A layer's commands live in cmd_<layer>*.cpp; leave them out with the layer.
foreach(layer ${TPGX_SKIP_LAYERS})
  list(FILTER TPGX_CLI_SOURCES EXCLUDE REGEX "/cmd_${layer}[^/]*\\.cpp$")
endforeach()
if(NOT TARGET tpgx_codegen)  # codegen/ is left out with explain/ too
  list(FILTER TPGX_CLI_SOURCES EXCLUDE REGEX "/cmd_codegen[^/]*\\.cpp$")
endif()
# The two files with a `using namespace tpgx::explain` go last: in a unity batch the directive
# would reach the files after it (cmake/unity.cmake).
foreach(last cmd_explain.cpp cmd_explain_whatif.cpp)
  if(${CMAKE_CURRENT_SOURCE_DIR}/${last} IN_LIST TPGX_CLI_SOURCES)
    list(REMOVE_ITEM TPGX_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${last})
    list(APPEND TPGX_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${last})
  endif()
endforeach()
add_executable(tpg-explain ${TPGX_CLI_SOURCES})
# Each of the 20 files spent most of its time on CLI11's inline code (docs/contributing.md):
# two units of 10 compile it twice instead of 20 times and still keep both cores busy.
tpgx_unity(tpg-explain)
target_compile_definitions(tpg-explain PRIVATE TPGX_VERSION="${PROJECT_VERSION}")
# The sanitizer build compiles the command's own files (option parsing and glue; the work is in
# the libraries, which keep -O1) at -O0: CLI11's inline code made each file take about 30 s at
# -O1 with ASan + UBSan against 10 s at -O0 (docs/contributing.md).
if(TPGX_SANITIZE)
  target_compile_options(tpg-explain PRIVATE -O0)
endif()
target_link_libraries(tpg-explain PRIVATE tpgx_forest tpgx_tpg tpgx_util CLI11::CLI11 Threads::Threads)
# Later layers link here as they appear (explain, render, webview).
target_link_libraries(tpg-explain PRIVATE tpgx_train)
foreach(lib tpgx_explain tpgx_render tpgx_webview tpgx_codegen tpgx_ppo tpgx_dist)
  if(TARGET ${lib})
    target_link_libraries(tpg-explain PRIVATE ${lib})
  endif()
endforeach()
