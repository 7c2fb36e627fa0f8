# cli/ wires the layers together into the tpg-explain command.
file(GLOB TPGX_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(tpg-explain ${TPGX_CLI_SOURCES})
target_compile_definitions(tpg-explain PRIVATE TPGX_VERSION="${PROJECT_VERSION}")
target_link_libraries(tpg-explain PRIVATE tpgx_forest tpgx_util CLI11::CLI11 Threads::Threads)
