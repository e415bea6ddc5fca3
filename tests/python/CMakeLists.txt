# The Python package's tests (pytest, Debian's python3-pytest), one CTest test per file so that
# `ctest -j` runs them side by side; they import the package from the build tree.
set_property(DIRECTORY PROPERTY LABELS python)  # ctest -L python
file(GLOB vipro_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${vipro_python_tests})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME "python: ${name}" COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
  set_tests_properties("python: ${name}" PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
foreach(slow_test test_examples test_interrupt)  # every example script; interrupts that wait for a signal
  if(TEST "python: ${slow_test}")
    set_property(TEST "python: ${slow_test}" APPEND PROPERTY LABELS slow)
  endif()
endforeach()
foreach(interrupt_test test_interrupt test_interrupt_phases)  # ctest -L interrupt: Ctrl-C at every phase
  if(TEST "python: ${interrupt_test}")
    set_property(TEST "python: ${interrupt_test}" APPEND PROPERTY LABELS interrupt)
  endif()
endforeach()
