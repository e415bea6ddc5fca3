# Exported CMake package: find_package(vipro) gives vipro::core, vipro::metrics, vipro::scene, ...
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS vipro_options vipro_core vipro_metrics vipro_scene vipro_layout vipro_navigation vipro_physics vipro_files vipro_figure vipro_io vipro_sim vipro_render vipro_analysis
  EXPORT viproTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS vipro RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/vipro DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/generated/include/vipro/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vipro)
install(EXPORT viproTargets NAMESPACE vipro:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vipro)

configure_package_config_file(cmake/viproConfig.cmake.in
  ${PROJECT_BINARY_DIR}/viproConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vipro)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/viproConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/viproConfig.cmake ${PROJECT_BINARY_DIR}/viproConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vipro)
