# Robustness (docs/contributing.md): the fuzzers' crashing inputs replayed through the loaders,
# and SIGKILL at random moments during atomic writes and during training.
add_executable(kill_writer kill_writer.cpp)
target_link_libraries(kill_writer PRIVATE tpgx_util)
target_include_directories(kill_writer PRIVATE ${CMAKE_SOURCE_DIR})

set(TPGX_ROBUSTNESS_LIBS tpgx_train tpgx_tpg tpgx_forest tpgx_util)
if(TARGET tpgx_explain)
  list(APPEND TPGX_ROBUSTNESS_LIBS tpgx_explain)
endif()
if(TARGET tpgx_ppo)
  list(APPEND TPGX_ROBUSTNESS_LIBS tpgx_ppo)
endif()
tpgx_add_test(test_robustness
  SOURCES test_fuzz_regressions.cpp test_kill_during_write.cpp
  LIBS ${TPGX_ROBUSTNESS_LIBS})
target_include_directories(test_robustness PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(test_robustness PRIVATE
  TPGX_KILL_WRITER_PATH="$<TARGET_FILE:kill_writer>"
  TPGX_FUZZ_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  $<$<TARGET_EXISTS:tpgx_explain>:TPGX_FUZZ_HAVE_EXPLAIN=1>
  $<$<TARGET_EXISTS:tpgx_ppo>:TPGX_FUZZ_HAVE_PPO=1>)
add_dependencies(test_robustness kill_writer)

tpgx_add_test(test_robustness_train
  SOURCES test_kill_training.cpp
  LIBS tpgx_train
  LABELS long)
target_include_directories(test_robustness_train PRIVATE ${CMAKE_SOURCE_DIR})
add_dependencies(test_robustness_train tpg-explain)

# Hostile inputs at every loader (params, env configs, agents, .dot, traces, both checkpoint
# formats): each refused with a ConfigError naming file and field. Outputs through the CLI.
if(TARGET tpgx_explain AND TARGET tpgx_ppo)
  tpgx_add_test(test_bad_inputs
    SOURCES test_bad_inputs.cpp
    LIBS tpgx_train tpgx_explain tpgx_ppo)
  target_include_directories(test_bad_inputs PRIVATE ${CMAKE_SOURCE_DIR})
endif()
tpgx_add_test(test_bad_outputs SOURCES test_bad_outputs.cpp LIBS tpgx_util)
target_include_directories(test_bad_outputs PRIVATE ${CMAKE_SOURCE_DIR})
add_dependencies(test_bad_outputs tpg-explain)
