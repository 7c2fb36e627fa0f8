# The PPO baseline's tests (docs/ppo.md). test_ppo_long trains for real (seconds to a minute).
tpgx_add_test(test_ppo
  SOURCES test_ppo_kernels.cpp test_ppo_math.cpp test_ppo_model.cpp test_ppo_torch.cpp
    test_ppo_trainer.cpp
  LIBS tpgx_ppo)
tpgx_add_test(test_ppo_long SOURCES test_ppo_long.cpp LIBS tpgx_ppo LABELS long)
