find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per concept: test_<concept>.cpp.
file(GLOB PI2KCCA_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
foreach(source ${PI2KCCA_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pi2kcca::pi2kcca GTest::gtest_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_compile_definitions(${name} PRIVATE PI2KCCA_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
# The kinematics test checks the core's forward pass against KDL's solvers on the core's
# own KDL chain, so it sees the core's private headers and KDL.
target_include_directories(test_robot_kinematics PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)
target_link_libraries(test_robot_kinematics PRIVATE pi2kcca_orocos_kdl)
# The path probabilities' exponential, the basis product, the noise's triangular product and
# the switch between vector widths are internals of the core (cpp/src).
target_include_directories(test_exp_nonpositive PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)
target_include_directories(test_basis_product PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)
target_include_directories(test_triangular_product PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)
target_include_directories(test_vector_width PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)
# So is the coupled exploration's Cholesky factor.
target_include_directories(test_cholesky_factor PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)
