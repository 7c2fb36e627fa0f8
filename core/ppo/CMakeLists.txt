# The PPO baseline (docs/ppo.md): SB3-faithful PPO on the drone forest, float32 MLPs.
add_library(tpgx_ppo STATIC
  config.cpp
  dense_kernels.cpp
  dense_kernels_generic.cpp
  gae.cpp
  loss.cpp
  minibatch.cpp
  mlp.cpp
  model.cpp
  teacher.cpp
  teacher_states.cpp
  optimizer.cpp
  trainer.cpp)
target_include_directories(tpgx_ppo PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tpgx_ppo PUBLIC tpgx_train tpgx_forest tpgx_util Eigen3::Eigen Threads::Threads)

# Results must not depend on the machine: the top-level -ffp-contract=off (no a*b+c contracted into
# an FMA) makes every kernel give the same bits on every instruction set (dense_kernels.hpp). No
# errno from sqrt, so Adam's loop can use vector units (IEEE sqrt is exact either way).
target_compile_options(tpgx_ppo PRIVATE -fno-math-errno)

# The dense kernels are built once more for AVX2 on x86-64 and chosen at run time, so a default
# build runs on any x86-64 CPU and is fast on recent ones. TPGX_PPO_ARCH (empty by default) adds
# -march=<value> to every PPO source, e.g. "native"; it changes speed only, never results.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(tpgx_ppo PRIVATE dense_kernels_avx2.cpp)
  set_source_files_properties(dense_kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  target_compile_definitions(tpgx_ppo PRIVATE TPGX_PPO_HAVE_AVX2_KERNELS=1)
else()
  target_compile_definitions(tpgx_ppo PRIVATE TPGX_PPO_HAVE_AVX2_KERNELS=0)
endif()
set(TPGX_PPO_ARCH "" CACHE STRING "-march= for every PPO source (empty: the portable default)")
if(TPGX_PPO_ARCH)
  target_compile_options(tpgx_ppo PRIVATE "-march=${TPGX_PPO_ARCH}")
endif()
# The kernels (dense_kernels_<isa>.cpp) each include dense_kernels_impl.hpp with their own
# TPGX_PPO_ROW_VECTORS, -m flags and pragma: each stays a translation unit of its own. So does
# trainer.cpp: its PpoTrainer::Impl holds types of the file's anonymous namespace, which GCC
# reports (-Wsubobject-linkage) once the file is included by a unity source.
set_source_files_properties(dense_kernels_generic.cpp dense_kernels_avx2.cpp trainer.cpp PROPERTIES
  SKIP_UNITY_BUILD_INCLUSION ON)
tpgx_unity(tpgx_ppo)
