add_library(tpgx_util STATIC
  atomic_file.cpp
  json_config.cpp
  csv.cpp
  sha256.cpp
  cbor_file.cpp
  memory_policy.cpp
  seed_range.cpp
  run_table.cpp
  run_statistics.cpp
  graphviz_lock.cpp)
target_include_directories(tpgx_util PUBLIC ${CMAKE_SOURCE_DIR})
find_package(OpenSSL REQUIRED)
target_link_libraries(tpgx_util PUBLIC nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto)
