# Installed CMake package: find_package(pi2kcca) gives the target pi2kcca::pi2kcca.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS pi2kcca EXPORT pi2kccaTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY cpp/include/pi2kcca DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(PI2KCCA_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pi2kcca)
install(EXPORT pi2kccaTargets NAMESPACE pi2kcca:: DESTINATION ${PI2KCCA_CMAKE_DIR})
configure_package_config_file(cmake/pi2kccaConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pi2kccaConfig.cmake INSTALL_DESTINATION ${PI2KCCA_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pi2kccaConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/pi2kccaConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/pi2kccaConfigVersion.cmake
  cmake/Pi2kccaDependencies.cmake
  DESTINATION ${PI2KCCA_CMAKE_DIR})
