# TPGX_PYTHON: the Python module tpg_explain (python/, docs/python.md). Decided before the
# libraries are configured, because the module needs them built as position-independent code.
#
# The interpreter is the first of -DPython3_EXECUTABLE, /usr/bin/python3 (Debian's, where
# python3-numpy installs numpy) and the python3 programs on PATH that can import numpy: a machine
# may have another python3 earlier on PATH (pyenv) without numpy. The tests run with the same one.
set(TPGX_PYTHON_REASON "")
if(TPGX_SANITIZE OR TPGX_FUZZ)
  # A sanitized extension needs libasan preloaded into python3 (LD_PRELOAD), which is fragile.
  set(TPGX_PYTHON_REASON "not built with TPGX_SANITIZE or TPGX_FUZZ (see docs/contributing.md)")
elseif("render" IN_LIST TPGX_SKIP_LAYERS OR "webview" IN_LIST TPGX_SKIP_LAYERS OR
       "explain" IN_LIST TPGX_SKIP_LAYERS)
  set(TPGX_PYTHON_REASON "needs the explain, render and webview layers (TPGX_SKIP_LAYERS)")
else()
  if(NOT Python3_EXECUTABLE)
    find_program(_tpgx_path_python3 NAMES python3 NO_CACHE)
    set(_tpgx_candidates /usr/bin/python3 ${_tpgx_path_python3})
    execute_process(COMMAND sh -c "command -v -a python3 2>/dev/null || which -a python3"
                    OUTPUT_VARIABLE _tpgx_all OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    string(REPLACE "\n" ";" _tpgx_all "${_tpgx_all}")
    list(APPEND _tpgx_candidates ${_tpgx_all})
    foreach(candidate IN LISTS _tpgx_candidates)
      if(EXISTS "${candidate}")
        execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE _tpgx_rc
                        OUTPUT_QUIET ERROR_QUIET)
        if(_tpgx_rc EQUAL 0)
          set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH "The Python interpreter of tpg_explain")
          break()
        endif()
      endif()
    endforeach()
  endif()
  if(NOT Python3_EXECUTABLE)
    set(TPGX_PYTHON_REASON "no python3 that can import numpy (apt-get install python3-numpy, or -DPython3_EXECUTABLE=...)")
  else()
    find_package(Python3 3.8 COMPONENTS Interpreter Development.Module)
    execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import numpy; print(numpy.__version__)"
                    RESULT_VARIABLE _tpgx_rc OUTPUT_VARIABLE TPGX_NUMPY_VERSION
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(NOT Python3_FOUND)
      set(TPGX_PYTHON_REASON "${Python3_EXECUTABLE}: no Python headers (apt-get install python3-dev)")
    elseif(NOT _tpgx_rc EQUAL 0)
      set(TPGX_PYTHON_REASON "${Python3_EXECUTABLE} cannot import numpy (apt-get install python3-numpy)")
    else()
      find_package(pybind11 2.6 CONFIG QUIET)
      if(NOT pybind11_FOUND)
        set(TPGX_PYTHON_REASON "pybind11 not found (apt-get install pybind11-dev python3-pybind11)")
      endif()
    endif()
  endif()
endif()

if(TPGX_PYTHON_REASON STREQUAL "")
  option(TPGX_PYTHON "Build the Python module tpg_explain (python/)" ON)
else()
  option(TPGX_PYTHON "Build the Python module tpg_explain (python/)" OFF)
  if(TPGX_PYTHON)
    message(FATAL_ERROR "TPGX_PYTHON is ON but the module cannot be built: ${TPGX_PYTHON_REASON}")
  endif()
endif()

if(TPGX_PYTHON)
  message(STATUS "tpg_explain Python module: ON (${Python3_EXECUTABLE}, Python ${Python3_VERSION}, "
                 "numpy ${TPGX_NUMPY_VERSION}, pybind11 ${pybind11_VERSION}); -DTPGX_PYTHON=OFF to leave it out")
  # Static libraries linked into a shared module must be position-independent. GCC would then
  # assume every global function may be interposed and stop inlining across them; our libraries
  # are static, nothing interposes them, so keep the executables' code as it was.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-fno-semantic-interposition)
  endif()
elseif(TPGX_PYTHON_REASON STREQUAL "")
  message(STATUS "tpg_explain Python module: OFF (TPGX_PYTHON=OFF)")
else()
  message(STATUS "tpg_explain Python module: OFF: ${TPGX_PYTHON_REASON}")
endif()
