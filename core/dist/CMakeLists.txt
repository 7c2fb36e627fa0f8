# core/dist: training over the processes of an Open MPI job (docs/distributed.md). Optional: with
# TPGX_MPI off, or without MPI, the same API runs one process and never touches MPI.
add_library(tpgx_dist STATIC mpi_session.cpp)
target_include_directories(tpgx_dist PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tpgx_dist PUBLIC tpgx_tpg)
if(TPGX_MPI)
  target_link_libraries(tpgx_dist PRIVATE MPI::MPI_CXX)
  target_compile_definitions(tpgx_dist PRIVATE TPGX_HAVE_MPI=1)
else()
  target_compile_definitions(tpgx_dist PRIVATE TPGX_HAVE_MPI=0)
endif()
