tpgx_add_test(test_tpg
  SOURCES test_gegelati_fixtures.cpp
  LIBS tpgx_tpg)
target_include_directories(test_tpg PRIVATE ${CMAKE_SOURCE_DIR})
