# python/: the tpg_explain package (docs/python.md). It sits beside cli/: it wires core, explain,
# render and webview together for Python users, as the CLI does for the shell.
#
# Everything lands in build/python, importable as it is (PYTHONPATH=build/python) and
# installable offline: pip install --no-index --no-build-isolation build/python.
set(TPGX_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "Where the tpg_explain package is built")

pybind11_add_module(tpgx_python_core MODULE NO_EXTRAS
  src/module.cpp
  src/py_convert.cpp
  src/numpy_batch.cpp
  src/forest_batch.cpp
  src/step_pool.cpp
  src/py_envs.cpp
  src/py_agents.cpp
  src/py_explain.cpp)
target_include_directories(tpgx_python_core PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(tpgx_python_core PRIVATE
  tpgx_webview tpgx_explain tpgx_render tpgx_ppo tpgx_train tpgx_forest tpgx_tpg tpgx_util
  nlohmann_json::nlohmann_json Threads::Threads)
set_target_properties(tpgx_python_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${TPGX_PYTHON_DIR}/tpg_explain)
# The extension is stripped of nothing and keeps -O3 from the build type; strip it at install.

# The pure-Python part of the package, copied (configure_file reruns when a file changes).
configure_file(tpg_explain/__init__.py ${TPGX_PYTHON_DIR}/tpg_explain/__init__.py @ONLY)
foreach(file envs.py spaces.py)
  configure_file(tpg_explain/${file} ${TPGX_PYTHON_DIR}/tpg_explain/${file} COPYONLY)
endforeach()
# What pip needs to install the built package into an environment (no network, no compiler).
configure_file(packaging/pyproject.toml.in ${TPGX_PYTHON_DIR}/pyproject.toml @ONLY)
configure_file(packaging/setup.py ${TPGX_PYTHON_DIR}/setup.py COPYONLY)
tpgx_unity(tpgx_python_core)
