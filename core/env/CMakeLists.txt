# The environment seam (docs/architecture.md): one config value and one episode interface over
# every task (the drone forest, the corridor).
add_library(tpgx_env STATIC env_config.cpp episode.cpp)
target_include_directories(tpgx_env PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tpgx_env PUBLIC tpgx_forest tpgx_corridor tpgx_util)
tpgx_unity(tpgx_env)
