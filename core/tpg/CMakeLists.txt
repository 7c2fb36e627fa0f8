add_library(tpgx_tpg STATIC
  instruction_set.cpp
  agent.cpp
  program_analysis.cpp
  compiled_agent.cpp
  agent_file.cpp
  gegelati_dot.cpp
  gegelati_export.cpp)
target_include_directories(tpgx_tpg PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tpgx_tpg PUBLIC tpgx_util nlohmann_json::nlohmann_json PRIVATE PkgConfig::GRAPHVIZ)

# Evolution (GEGELATI's algorithm) lives beside the engine it evolves.
target_sources(tpgx_tpg PRIVATE
  evolution/params.cpp
  evolution/program_mutation.cpp
  evolution/gegelati_program_mutation.cpp
  evolution/archive.cpp
  evolution/population.cpp
  evolution/edge_mirror.cpp
  evolution/crossover.cpp
  evolution/gegelati_population.cpp
  evolution/evaluation_episode.cpp
  evolution/result_codec.cpp
  evolution/trainer.cpp
  evolution/selection_rules.cpp
  evolution/trainer_checkpoint.cpp)
target_link_libraries(tpgx_tpg PUBLIC Threads::Threads)
tpgx_unity(tpgx_tpg)
