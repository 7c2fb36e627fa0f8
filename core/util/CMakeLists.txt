# The commit the binary is built from: regenerated at every build (cheap), rewritten only on change.
set(TPGX_BUILD_INFO "${CMAKE_BINARY_DIR}/generated/build_info.cpp")
add_custom_target(tpgx_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${TPGX_BUILD_INFO}
          -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${TPGX_BUILD_INFO}
  COMMENT "Recording the source commit")

add_library(tpgx_util STATIC
  atomic_file.cpp
  json_config.cpp
  json_reader.cpp
  csv.cpp
  sha256.cpp
  cbor_file.cpp
  memory_policy.cpp
  seed_range.cpp
  run_table.cpp
  run_statistics.cpp
  graphviz_lock.cpp
  thread_pool.cpp
  ${TPGX_BUILD_INFO})
add_dependencies(tpgx_util tpgx_build_info)
target_include_directories(tpgx_util PUBLIC ${CMAKE_SOURCE_DIR})
find_package(OpenSSL REQUIRED)
target_link_libraries(tpgx_util PUBLIC nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto)
target_link_libraries(tpgx_util PUBLIC Threads::Threads)
# The commit file changes with every commit: alone, it is all that a commit recompiles.
set_source_files_properties(${TPGX_BUILD_INFO} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
tpgx_unity(tpgx_util)
