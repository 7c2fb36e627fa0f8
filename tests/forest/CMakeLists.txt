# The simulator's tests (docs/forest.md). test_forest_alloc replaces operator new, so it is a
# program of its own; test_forest_cli runs the built tpg-explain.
tpgx_add_test(test_forest
  SOURCES test_geometry.cpp test_config.cpp test_forest_generation.cpp test_lidar.cpp
          test_actions_dynamics.cpp test_env.cpp
          test_lidar_noise.cpp test_previous_scan.cpp test_sector_minima.cpp
  LIBS tpgx_forest GTest::gmock)
tpgx_add_test(test_forest_alloc SOURCES test_env_alloc.cpp LIBS tpgx_forest)
tpgx_add_test(test_forest_cli SOURCES test_forest_cli.cpp LIBS tpgx_forest)
add_dependencies(test_forest_cli tpg-explain)
tpgx_add_test(test_forest_long SOURCES test_lidar_long.cpp LIBS tpgx_forest LABELS long)
# An agent that reads the previous scan too (previous_scan) through every command.
tpgx_add_test(test_previous_scan_cli SOURCES test_previous_scan_cli.cpp LIBS tpgx_util)
add_dependencies(test_previous_scan_cli tpg-explain)
# An agent that reads sector minima too (lidar_sector_minima) through every command.
tpgx_add_test(test_sector_minima_cli SOURCES test_sector_minima_cli.cpp LIBS tpgx_util)
add_dependencies(test_sector_minima_cli tpg-explain)
