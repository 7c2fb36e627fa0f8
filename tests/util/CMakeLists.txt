tpgx_add_test(test_util
  SOURCES test_json_reader.cpp test_run_statistics.cpp test_thread_pool.cpp test_atomic_file.cpp
  LIBS tpgx_util)
target_include_directories(test_util PRIVATE ${CMAKE_SOURCE_DIR})
