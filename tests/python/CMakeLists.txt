# The Python module's tests (pytest), one CTest test per file, run with the interpreter the
# module was built for (Python3_EXECUTABLE) on the package in build/python.
if(NOT TARGET tpgx_python_core)
  return()
endif()
file(GLOB TPGX_PYTEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file ${TPGX_PYTEST_FILES})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME python_${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file})
  set_tests_properties(python_${name} PROPERTIES
    LABELS python
    ENVIRONMENT "PYTHONPATH=${TPGX_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;TPGX_SOURCE_DIR=${CMAKE_SOURCE_DIR};TPGX_CLI_PATH=$<TARGET_FILE:tpg-explain>;TPGX_PYTHON_DIR=${TPGX_PYTHON_DIR};TPGX_DEFAULT_FIXTURES=${TPGX_SHARED_DIR}/fixtures/gegelati")
endforeach()
