# The independent validation suite: every reference is computed from first principles with
# numpy, scipy and networkx, never with vipro's own code (see tests/validation/README.md).
# One CTest test per file, label "validation": `ctest -L validation`.
set_property(DIRECTORY PROPERTY LABELS validation)  # ctest -L validation
file(GLOB vipro_validation_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${vipro_validation_tests})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME "validation: ${name}" COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
  set_tests_properties("validation: ${name}" PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg;VIPRO_EXE=$<TARGET_FILE:vipro>"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
foreach(slow_test test_critical_gain test_settling)  # hundreds of cases with dense numpy references
  if(TEST "validation: ${slow_test}")
    set_property(TEST "validation: ${slow_test}" APPEND PROPERTY LABELS slow)
  endif()
endforeach()
