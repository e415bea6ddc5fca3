# The installed CMake package, used by a project outside the tree (find_package(vipro)).
set_property(DIRECTORY PROPERTY LABELS package)  # ctest -L package
add_test(NAME "package: find_package(vipro) from a project outside the tree"
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work -P ${CMAKE_CURRENT_SOURCE_DIR}/consume.cmake)
set_property(TEST "package: find_package(vipro) from a project outside the tree" APPEND PROPERTY LABELS slow)

# The Python package, pip-installed from the source tree into a fresh venv (offline); the backend
# reuses this build tree, so the test compiles nothing and takes seconds.
if(TARGET vipro_python)
  add_test(NAME "package: pip install into a venv, import vipro from outside the tree"
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/pip_install.py ${PROJECT_SOURCE_DIR}
      ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pip-work ${PROJECT_VERSION})
  # ~2 s of CPU, but pip's start-up and the venv take 27 s on a loaded machine (load 21 on 2 cores)
  set_property(TEST "package: pip install into a venv, import vipro from outside the tree" APPEND PROPERTY LABELS slow)
endif()
