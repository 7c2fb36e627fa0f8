# The drone-forest simulator (docs/forest.md): config, geometry, forest, LiDAR, actions, env.
add_library(tpgx_forest STATIC
  actions.cpp
  config.cpp
  env.cpp
  forest.cpp
  lidar.cpp
  lidar_noise.cpp
  random_rollout.cpp)
target_include_directories(tpgx_forest PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tpgx_forest PUBLIC tpgx_util)
tpgx_unity(tpgx_forest)
