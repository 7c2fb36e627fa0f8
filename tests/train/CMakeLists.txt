tpgx_add_test(test_training
  SOURCES test_training.cpp
  LIBS tpgx_train
  LABELS long)
target_include_directories(test_training PRIVATE ${CMAKE_SOURCE_DIR})
add_dependencies(test_training tpg-explain)
tpgx_add_test(test_learning_curve SOURCES test_learning_curve.cpp LIBS tpgx_train)
target_include_directories(test_learning_curve PRIVATE ${CMAKE_SOURCE_DIR})
add_dependencies(test_learning_curve tpg-explain)
tpgx_add_test(test_agent_loading SOURCES test_agent_loading.cpp LIBS tpgx_train)
target_include_directories(test_agent_loading PRIVATE ${CMAKE_SOURCE_DIR})
# Worker-thread errors end in main()'s one mapping: cli/exit_status.cpp is compiled in.
tpgx_add_test(test_worker_errors
  SOURCES test_worker_errors.cpp ${CMAKE_SOURCE_DIR}/cli/exit_status.cpp
  LIBS tpgx_train)
target_include_directories(test_worker_errors PRIVATE ${CMAKE_SOURCE_DIR})
# A run with the params key "instructions" (the study's set and min) through every command.
tpgx_add_test(test_instructions_cli SOURCES test_instructions_cli.cpp LIBS tpgx_util)
add_dependencies(test_instructions_cli tpg-explain)
# The forest's mirror for pMirrorEdge, and a run with the key.
tpgx_add_test(test_environment_mirror SOURCES test_environment_mirror.cpp LIBS tpgx_train tpgx_corridor)
target_include_directories(test_environment_mirror PRIVATE ${CMAKE_SOURCE_DIR})
add_dependencies(test_environment_mirror tpg-explain)
