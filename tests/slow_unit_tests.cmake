# Read by CTest after the Catch2 cases it discovered (tests/CMakeLists.txt adds it to
# TEST_INCLUDE_FILES): those cases exist only once their binary is built, so the slow label reaches
# the ones listed in slow_unit_tests.txt here. The release suite runs them; the fast preset and the
# sanitizer suite leave them out.
file(STRINGS "${CMAKE_CURRENT_LIST_DIR}/slow_unit_tests.txt" slow_unit_tests REGEX "^[^#]" ENCODING UTF-8)
foreach(test_name IN LISTS slow_unit_tests)
  set_tests_properties("${test_name}" PROPERTIES LABELS "unit;slow")
endforeach()
