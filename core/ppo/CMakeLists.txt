# The PPO baseline (docs/ppo.md): SB3-faithful PPO on the drone forest, Eigen MLPs in float32.
add_library(tpgx_ppo STATIC
  config.cpp
  gae.cpp
  loss.cpp
  mlp.cpp
  model.cpp
  optimizer.cpp
  trainer.cpp)
target_include_directories(tpgx_ppo PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(tpgx_ppo PUBLIC tpgx_train tpgx_forest tpgx_util Eigen3::Eigen Threads::Threads)
# The numeric kernels are built for the build machine's vector units (AVX2/AVX-512 FMA: about 3x
# the training speed of baseline SSE2). Headers expose no Eigen, so other code is unaffected;
# set TPGX_PPO_ARCH to "" for a portable build, or e.g. x86-64-v3.
set(TPGX_PPO_ARCH "native" CACHE STRING "-march= for core/ppo's numeric kernels (empty: compiler default)")
if(TPGX_PPO_ARCH)
  set_source_files_properties(mlp.cpp loss.cpp optimizer.cpp PROPERTIES COMPILE_OPTIONS
    "-march=${TPGX_PPO_ARCH};$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")  # GCC 12 false positive in Eigen AVX-512; clang has no such flag
endif()
