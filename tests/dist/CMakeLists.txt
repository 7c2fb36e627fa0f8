# Distributed training (core/dist) through the real mpirun: only in MPI builds (label mpi).
if(TPGX_MPI)
  find_program(TPGX_MPIRUN_PROGRAM NAMES mpirun mpiexec REQUIRED)
  tpgx_add_test(test_distributed SOURCES test_distributed.cpp LIBS tpgx_tpg LABELS "mpi;long")
  target_include_directories(test_distributed PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(test_distributed PRIVATE TPGX_MPIRUN="${TPGX_MPIRUN_PROGRAM}")
  add_dependencies(test_distributed tpg-explain)
endif()
