tpgx_add_test(test_prune
  SOURCES test_prune.cpp
  LIBS tpgx_explain)
target_include_directories(test_prune PRIVATE ${CMAKE_SOURCE_DIR})
