# codegen/: agents as self-contained C99 libraries for flight controllers (docs/codegen.md).
# Builds on core (the agent, its intron analysis and the engine it must equal) and explain
# (the exact tier of prune, traced episodes for verification); cli wires it.
if(NOT TARGET tpgx_explain)
  message(STATUS "codegen/ needs explain/: left out")
  return()
endif()
add_library(tpgx_codegen STATIC
  c_program.cpp
  c_library.cpp
  support_files.cpp
  cost.cpp
  prepare.cpp
  toolchain.cpp
  verify.cpp
  report.cpp)
target_include_directories(tpgx_codegen PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tpgx_codegen PUBLIC tpgx_explain tpgx_tpg tpgx_util nlohmann_json::nlohmann_json)
tpgx_unity(tpgx_codegen)
