# testkit/: agents built in code for the tests and the benchmarks (never part of a product
# library, never linked by the CLI or the Python module).
add_library(tpgx_testkit STATIC synthetic_agent.cpp)
target_include_directories(tpgx_testkit PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tpgx_testkit PUBLIC tpgx_tpg tpgx_forest tpgx_util)
