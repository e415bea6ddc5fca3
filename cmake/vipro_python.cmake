# The interpreter the Python package is built for, and pybind11. Python_EXECUTABLE when given: pip's
# backend (tools/packaging/vipro_backend.py) passes the interpreter it runs under. Otherwise the
# first python3 on PATH that imports numpy, which the package needs at run time: a venv's when one
# is active, and past a pyenv or conda python that lacks numpy (its tests would fail on import).

# find_program's VALIDATOR: rejects an interpreter without numpy
function(vipro_python_has_numpy result candidate)
  execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    set(${result} FALSE PARENT_SCOPE)
  endif()
endfunction()

if(NOT DEFINED Python_EXECUTABLE)
  find_program(VIPRO_PYTHON_WITH_NUMPY NAMES python3 python NAMES_PER_DIR VALIDATOR vipro_python_has_numpy
    DOC "the first python3 on PATH that imports numpy (the Python package's interpreter)")
  if(VIPRO_PYTHON_WITH_NUMPY)
    set(Python_EXECUTABLE "${VIPRO_PYTHON_WITH_NUMPY}")
  endif()
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
