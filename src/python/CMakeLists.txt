# The Python package: the extension vipro._vipro and the pure-Python part from python/vipro,
# together in <build>/python/vipro, so that PYTHONPATH=<build>/python imports it from the build
# tree; pip's backend packs that folder into a wheel, and `cmake --install --component python`
# copies it into VIPRO_PYTHON_INSTALL_DIR.
pybind11_add_module(vipro_python MODULE module.cpp scene_binding.cpp run_binding.cpp simulation_binding.cpp
  recorder.cpp python_law.cpp sweep_binding.cpp engine_calls.cpp call_stop.cpp)
set_target_properties(vipro_python PROPERTIES OUTPUT_NAME _vipro
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/vipro)
target_link_libraries(vipro_python PRIVATE vipro_app vipro::io vipro::options)
target_include_directories(vipro_python PRIVATE ${PROJECT_BINARY_DIR}/generated/include)

file(GLOB vipro_python_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/vipro/*.py
  ${PROJECT_SOURCE_DIR}/python/vipro/*.pyi ${PROJECT_SOURCE_DIR}/python/vipro/py.typed)
add_custom_target(vipro_python_files ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/python/vipro
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${vipro_python_sources} ${PROJECT_BINARY_DIR}/python/vipro
  COMMENT "the vipro Python package into ${PROJECT_BINARY_DIR}/python")
add_dependencies(vipro_python vipro_python_files)

# `cmake --install build/release --component python` puts the package where the interpreter it was
# built for imports packages from (Python_SITEARCH: a venv's site-packages; Debian's python3:
# /usr/lib/python3/dist-packages). That place is outside the install prefix, so a plain `cmake
# --install` (the C++ program and libraries, into a prefix) leaves it alone: EXCLUDE_FROM_ALL.
# `pip install .` (pyproject.toml) is the usual way; it does not use these rules.
set(VIPRO_PYTHON_INSTALL_DIR "${Python_SITEARCH}"
  CACHE PATH "where cmake --install --component python puts the vipro package")
install(TARGETS vipro_python LIBRARY DESTINATION ${VIPRO_PYTHON_INSTALL_DIR}/vipro
  COMPONENT python EXCLUDE_FROM_ALL)
install(FILES ${vipro_python_sources} DESTINATION ${VIPRO_PYTHON_INSTALL_DIR}/vipro
  COMPONENT python EXCLUDE_FROM_ALL)
