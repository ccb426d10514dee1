# System dependencies from Debian (docs/design.md §4). Included by the build and by the
# installed package config, so a C++ user gets the same targets.
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.3 NO_MODULE)
find_dependency(orocos_kdl)
find_dependency(urdfdom)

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
