# The environment seam (docs/architecture.md): the corridor, the env config's kinds, the episode
# interface against the forest's simulator; test_corridor_cli runs every command on the corridor.
tpgx_add_test(test_env SOURCES test_env_seam.cpp LIBS tpgx_env tpgx_train)
tpgx_add_test(test_corridor_cli SOURCES test_corridor_cli.cpp LIBS tpgx_env tpgx_util)
add_dependencies(test_corridor_cli tpg-explain)
# PPO through the seam: train --algo ppo on the corridor, then eval, trace, --verify and why.
tpgx_add_test(test_ppo_corridor_cli SOURCES test_ppo_corridor_cli.cpp LIBS tpgx_util)
add_dependencies(test_ppo_corridor_cli tpg-explain)
