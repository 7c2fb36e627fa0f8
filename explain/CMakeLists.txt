# explain/: decision traces, usage statistics, attribution and counterfactuals (docs/explain.md,
# docs/trace-format.md). Knows core/ only: never render/, webview/ or cli/.
add_library(tpgx_explain STATIC
  json_values.cpp
  input_names.cpp
  program_formula.cpp
  episode.cpp
  trace.cpp
  trace_json.cpp
  trace_compare.cpp
  graph_structure.cpp
  stats.cpp
  stats_file.cpp
  attribution.cpp
  answer.cpp
  why_document.cpp
  importance.cpp
  ppo_attribution.cpp
  ppo_trace.cpp)
target_include_directories(tpgx_explain PUBLIC ${CMAKE_SOURCE_DIR})
if(TARGET Boost::headers)
  set(TPGX_EXPLAIN_BOOST Boost::headers)
else()
  set(TPGX_EXPLAIN_BOOST Boost::boost)
endif()
target_link_libraries(tpgx_explain
  PUBLIC tpgx_tpg tpgx_env tpgx_forest tpgx_ppo tpgx_util nlohmann_json::nlohmann_json
  PRIVATE ${TPGX_EXPLAIN_BOOST})

# Pruning with proof (docs/pruning.md): interval bounds and the prune tiers.
target_sources(tpgx_explain PRIVATE interval_bounds.cpp prune.cpp)

# Explanations that reach the outcome (docs/explain.md): counterfactual rollouts and certified
# robustness radii.
target_sources(tpgx_explain PRIVATE whatif.cpp robustness.cpp)
tpgx_unity(tpgx_explain)
