tpgx_add_test(test_tpg
  SOURCES test_gegelati_fixtures.cpp test_gegelati_export.cpp test_decision.cpp test_agent_file.cpp
    test_params.cpp
  LIBS tpgx_tpg)
target_include_directories(test_tpg PRIVATE ${CMAKE_SOURCE_DIR})

# Evolution operators in both rule sets (default and "gegelati-1.4").
tpgx_add_test(test_evolution
  SOURCES test_program_mutation.cpp test_team_mutation.cpp test_archive_selection.cpp
    test_crossover.cpp
  LIBS tpgx_tpg)
target_include_directories(test_evolution PRIVATE ${CMAKE_SOURCE_DIR})

# The engine's core compiled again with one extra opcode (extra_opcode/extra_opcode.hpp,
# force-included): only the files that load, hash and run agents and mutate populations.
set(TPGX_EXTRA_OPCODE_SOURCES
  instruction_set.cpp agent.cpp program_analysis.cpp compiled_agent.cpp agent_file.cpp
  evolution/params.cpp evolution/program_mutation.cpp evolution/gegelati_program_mutation.cpp
  evolution/archive.cpp evolution/population.cpp evolution/edge_mirror.cpp evolution/crossover.cpp
  evolution/gegelati_population.cpp
  evolution/selection_rules.cpp)
list(TRANSFORM TPGX_EXTRA_OPCODE_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/core/tpg/)
add_executable(tpgx_extra_opcode_engine extra_opcode/extra_opcode_main.cpp
  extra_opcode/fingerprints.cpp ${TPGX_EXTRA_OPCODE_SOURCES})
target_include_directories(tpgx_extra_opcode_engine PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_options(tpgx_extra_opcode_engine PRIVATE
  -include ${CMAKE_CURRENT_SOURCE_DIR}/extra_opcode/extra_opcode.hpp)
target_link_libraries(tpgx_extra_opcode_engine PRIVATE tpgx_util nlohmann_json::nlohmann_json)
tpgx_unity(tpgx_extra_opcode_engine)

tpgx_add_test(test_instruction_set
  SOURCES test_instruction_set.cpp extra_opcode/fingerprints.cpp
  LIBS tpgx_tpg)
target_include_directories(test_instruction_set PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(test_instruction_set PRIVATE
  TPGX_EXTRA_OPCODE_ENGINE="$<TARGET_FILE:tpgx_extra_opcode_engine>")
add_dependencies(test_instruction_set tpgx_extra_opcode_engine)
