# The installed CMake package, used by a project outside the tree (find_package(vipro)).
set_property(DIRECTORY PROPERTY LABELS package)  # ctest -L package
add_test(NAME "package: find_package(vipro) from a project outside the tree"
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work -P ${CMAKE_CURRENT_SOURCE_DIR}/consume.cmake)
set_property(TEST "package: find_package(vipro) from a project outside the tree" APPEND PROPERTY LABELS slow)

# The Python package, pip-installed from the source tree into a fresh venv (offline); the backend
# reuses this build tree when it is up to date (it compiles nothing: seconds), and otherwise builds
# the extension in a tree of its own (the clone's build/pip-test/build, kept between runs and shared
# by its build trees' suites, under a lock): rebuilt here, a source edited mid-suite gave the Python
# tests beside it a half-written _vipro.so to import.
if(TARGET vipro_python)
  add_test(NAME "package: pip install into a venv, import vipro from outside the tree"
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/pip_install.py ${PROJECT_SOURCE_DIR}
      ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/build/pip-test ${PROJECT_VERSION})
  set_property(TEST "package: pip install into a venv, import vipro from outside the tree" APPEND PROPERTY LABELS slow)
endif()
