# Benchmarks (Google Benchmark); speed targets live here, never in unit tests.

# The drone-forest simulator (docs/forest.md).
add_executable(bench_forest bench_forest.cpp)
target_link_libraries(bench_forest PRIVATE tpgx_forest benchmark::benchmark)
target_compile_definitions(bench_forest PRIVATE TPGX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The HTML report (webview/): writing a 1200-step episode's report (target: <= 3 s, <= 10 MB).
if(TARGET tpgx_webview)
  add_executable(bench_webview bench_webview.cpp)
  target_link_libraries(bench_webview PRIVATE tpgx_webview tpgx_testkit benchmark::benchmark)
  target_compile_definitions(bench_webview PRIVATE TPGX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

# The TPG engine (core/tpg): decisions/s, effective lines/s, study generations.
add_executable(bench_tpg bench_tpg.cpp)
target_link_libraries(bench_tpg PRIVATE tpgx_train benchmark::benchmark)
target_compile_definitions(bench_tpg PRIVATE TPGX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The explain layer (explain/): traced vs untraced episode, trace file, verify, why, stats.
if(TARGET tpgx_explain)
  add_executable(bench_explain bench_explain.cpp)
  target_link_libraries(bench_explain PRIVATE tpgx_explain tpgx_testkit benchmark::benchmark)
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
  target_link_libraries(bench_render PRIVATE tpgx_render tpgx_testkit benchmark::benchmark)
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

# Generated C (codegen/) against the interpreter, single thread: decisions/s on GEGELATI's full
# graph (every root, and its root teams) and on the bundled agents, plain and pruned with the
# exact tier, and how often the --float variant decides differently. The built tpg-explain
# writes the C at build time; it is compiled here with -O2 (-std=c99, warnings as errors).
if(TARGET tpgx_codegen)
  set(TPGX_BENCH_GEN ${CMAKE_CURRENT_BINARY_DIR}/codegen)
  set(TPGX_BENCH_GEN_SOURCES "")
  # tpgx_bench_codegen(PREFIX AGENT_FILE [codegen options...])
  function(tpgx_bench_codegen prefix agent)
    set(out ${TPGX_BENCH_GEN}/${prefix})
    add_custom_command(
      OUTPUT ${out}/${prefix}.c ${out}/${prefix}.h
      # codegen writes DIR itself but, as every -o, refuses a missing parent folder.
      COMMAND ${CMAKE_COMMAND} -E make_directory ${TPGX_BENCH_GEN}
      COMMAND tpg-explain codegen ${agent} -o ${out} --name ${prefix} --all-roots --arm-gcc none
              ${ARGN}
      DEPENDS tpg-explain ${agent}
      COMMENT "tpg-explain codegen: ${prefix}"
      VERBATIM)
    set(TPGX_BENCH_GEN_SOURCES ${TPGX_BENCH_GEN_SOURCES} ${out}/${prefix}.c PARENT_SCOPE)
  endfunction()
  set(agents ${CMAKE_SOURCE_DIR}/examples/agents)
  foreach(name static50 static100 dynamic)
    tpgx_bench_codegen(${name} ${agents}/${name}.json)
    tpgx_bench_codegen(${name}_pruned ${agents}/${name}.json --prune exact)
    tpgx_bench_codegen(${name}_float ${agents}/${name}.json --float)
  endforeach()
  set(full_dot ${TPGX_SHARED_DIR}/fixtures/gegelati/gegelati_full.dot)
  set(have_full 0)
  if(EXISTS ${full_dot})
    set(have_full 1)
    tpgx_bench_codegen(gegelati_full ${full_dot})
    tpgx_bench_codegen(gegelati_full_pruned ${full_dot} --prune exact)
    tpgx_bench_codegen(gegelati_full_float ${full_dot} --float)
  endif()
  set_source_files_properties(${TPGX_BENCH_GEN_SOURCES} PROPERTIES
    GENERATED TRUE COMPILE_OPTIONS "-std=c99;-O2;-pedantic")
  add_executable(bench_codegen bench_codegen.cpp ${TPGX_BENCH_GEN_SOURCES})
  target_include_directories(bench_codegen PRIVATE ${TPGX_BENCH_GEN})
  target_link_libraries(bench_codegen PRIVATE tpgx_codegen benchmark::benchmark m)
  target_compile_definitions(bench_codegen PRIVATE
    TPGX_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TPGX_DEFAULT_FIXTURES="${TPGX_SHARED_DIR}/fixtures/gegelati"
    TPGX_BENCH_GEGELATI_FULL=${have_full})
endif()
