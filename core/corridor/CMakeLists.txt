# The corridor (docs/corridor-format.md): a second, small environment behind the seam of core/env.
add_library(tpgx_corridor STATIC config.cpp env.cpp)
target_include_directories(tpgx_corridor PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tpgx_corridor PUBLIC tpgx_util)
tpgx_unity(tpgx_corridor)
