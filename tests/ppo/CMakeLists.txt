# The PPO baseline's tests (docs/ppo.md). test_ppo_long trains for real (seconds to a minute).
tpgx_add_test(test_ppo
  SOURCES test_ppo_kernels.cpp test_ppo_math.cpp test_ppo_model.cpp test_ppo_torch.cpp
    test_ppo_trainer.cpp
  LIBS tpgx_ppo)
tpgx_add_test(test_ppo_long SOURCES test_ppo_long.cpp LIBS tpgx_ppo LABELS long)
# The teacher of TPG training (core/ppo/teacher.hpp), through the trainer and the CLI.
tpgx_add_test(test_ppo_teacher SOURCES test_ppo_teacher.cpp LIBS tpgx_ppo)
target_include_directories(test_ppo_teacher PRIVATE ${CMAKE_SOURCE_DIR})
add_dependencies(test_ppo_teacher tpg-explain)
