tpgx_add_test(test_tpg
  SOURCES test_gegelati_fixtures.cpp test_gegelati_export.cpp test_decision.cpp test_agent_file.cpp
    test_params.cpp
  LIBS tpgx_tpg)
target_include_directories(test_tpg PRIVATE ${CMAKE_SOURCE_DIR})

# Evolution operators in both rule sets (default and "gegelati-1.4").
tpgx_add_test(test_evolution
  SOURCES test_program_mutation.cpp test_team_mutation.cpp test_archive_selection.cpp
  LIBS tpgx_tpg)
target_include_directories(test_evolution PRIVATE ${CMAKE_SOURCE_DIR})
