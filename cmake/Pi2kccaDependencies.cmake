# System dependencies from Debian (docs/design.md §4). Included by the build and by the
# installed package config, so a C++ user gets the same targets.
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.3 NO_MODULE)
find_dependency(orocos_kdl)
find_dependency(urdfdom)

# Spectra (header-only partial symmetric eigensolvers, used by the fast KCCA path). Its
# config is named "spectra" and defines Spectra::Spectra. Missing, it stops the build (or
# find_package(pi2kcca)) with what to install, not later with an unknown target.
find_package(spectra 1.0 CONFIG QUIET)
if(NOT spectra_FOUND)
  set(PI2KCCA_SPECTRA_MISSING
      "Spectra >= 1.0 not found: install Debian's libspectra-dev (scripts/setup.sh does) or add the prefix of its CMake config (spectra-config.cmake) to CMAKE_PREFIX_PATH")
  if(CMAKE_FIND_PACKAGE_NAME)
    set(${CMAKE_FIND_PACKAGE_NAME}_NOT_FOUND_MESSAGE "${PI2KCCA_SPECTRA_MISSING}")
    set(${CMAKE_FIND_PACKAGE_NAME}_FOUND FALSE)
    return()
  endif()
  message(FATAL_ERROR "${PI2KCCA_SPECTRA_MISSING}")
endif()

# Debian's orocos_kdl config defines variables only: wrap them in an imported target.
if(NOT TARGET pi2kcca_orocos_kdl)
  find_library(PI2KCCA_KDL_LIBRARY NAMES ${orocos_kdl_LIBRARIES} orocos-kdl REQUIRED)
  find_path(PI2KCCA_KDL_INCLUDE_DIR kdl/chain.hpp REQUIRED)
  add_library(pi2kcca_orocos_kdl UNKNOWN IMPORTED)
  set_target_properties(pi2kcca_orocos_kdl PROPERTIES
    IMPORTED_LOCATION "${PI2KCCA_KDL_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${PI2KCCA_KDL_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES Eigen3::Eigen)
endif()
