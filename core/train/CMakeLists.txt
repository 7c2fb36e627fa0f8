# Glue between the simulator and the engine: the forest as a learning environment, evaluation.
add_library(tpgx_train STATIC agent_loading.cpp environment_mirror.cpp forest_task.cpp learning_curve.cpp
  root_selection.cpp)
target_include_directories(tpgx_train PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tpgx_train PUBLIC tpgx_tpg tpgx_env tpgx_forest tpgx_util Threads::Threads)
tpgx_unity(tpgx_train)
