# The explain layer's tests (docs/explain.md). test_explain_cli runs the built tpg-explain;
# test_explain_long carries the label "long".
tpgx_add_test(test_explain
  SOURCES test_trace.cpp test_attribution.cpp test_stats.cpp test_formula.cpp
          test_ppo_attribution.cpp test_stats_file.cpp test_input_names.cpp
  LIBS tpgx_explain)
# Explanations that reach the outcome: counterfactual rollouts and certified radii.
tpgx_add_test(test_whatif SOURCES test_whatif.cpp test_robustness.cpp LIBS tpgx_explain)
tpgx_add_test(test_whatif_cli SOURCES test_whatif_cli.cpp LIBS tpgx_explain)
add_dependencies(test_whatif_cli tpg-explain)
tpgx_add_test(test_explain_cli SOURCES test_explain_cli.cpp LIBS tpgx_explain)
add_dependencies(test_explain_cli tpg-explain)
tpgx_add_test(test_explain_long SOURCES test_explain_long.cpp LIBS tpgx_explain LABELS long)
