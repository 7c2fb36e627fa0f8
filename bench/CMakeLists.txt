# Benchmarks (Google Benchmark); speed targets live here, never in unit tests.

# The drone-forest simulator (docs/forest.md).
add_executable(bench_forest bench_forest.cpp)
target_link_libraries(bench_forest PRIVATE tpgx_forest benchmark::benchmark)
target_compile_definitions(bench_forest PRIVATE TPGX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The HTML report (webview/): writing a 1200-step episode's report (target: <= 3 s, <= 10 MB).
if(TARGET tpgx_webview)
  add_executable(bench_webview bench_webview.cpp)
  target_link_libraries(bench_webview PRIVATE tpgx_webview benchmark::benchmark)
  target_compile_definitions(bench_webview PRIVATE TPGX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# The TPG engine (core/tpg): decisions/s, effective lines/s, study generations.
add_executable(bench_tpg bench_tpg.cpp)
target_link_libraries(bench_tpg PRIVATE tpgx_train benchmark::benchmark)
target_compile_definitions(bench_tpg PRIVATE TPGX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The explain layer (explain/): traced vs untraced episode, trace file, verify, why, stats.
if(TARGET tpgx_explain)
  add_executable(bench_explain bench_explain.cpp)
  target_link_libraries(bench_explain PRIVATE tpgx_explain benchmark::benchmark)
  target_compile_definitions(bench_explain PRIVATE
    TPGX_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TPGX_DEFAULT_FIXTURES="${TPGX_SHARED_DIR}/fixtures/gegelati")
  # Counterfactual rollouts over whole episodes and certified radii of the bundled agents.
  add_executable(bench_whatif bench_whatif.cpp)
  target_link_libraries(bench_whatif PRIVATE tpgx_explain benchmark::benchmark)
  target_compile_definitions(bench_whatif PRIVATE TPGX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# Pictures (render/): trajectory image and frames of a 1200-step episode, graph SVG of the bundled
# agents and of a synthetic 400-team graph.
if(TARGET tpgx_render)
  add_executable(bench_render bench_render.cpp)
  target_link_libraries(bench_render PRIVATE tpgx_render benchmark::benchmark)
  target_compile_definitions(bench_render PRIVATE
    TPGX_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TPGX_DEFAULT_FIXTURES="${TPGX_SHARED_DIR}/fixtures/gegelati")
endif()

# The PPO baseline (core/ppo): training steps/s (target >= 30,000 on 2 cores), per-decision cost.
if(TARGET tpgx_ppo)
  add_executable(bench_ppo bench_ppo.cpp)
  target_link_libraries(bench_ppo PRIVATE tpgx_ppo benchmark::benchmark)
  target_compile_definitions(bench_ppo PRIVATE TPGX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
