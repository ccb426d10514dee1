cmake_minimum_required(VERSION 3.18)
project(pi2kcca VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PI2KCCA_BUILD_TESTS "Build the GoogleTest suite (ctest)" ON)
option(PI2KCCA_BUILD_PYTHON "Build the pybind11 module pi2kcca._core" OFF)
option(PI2KCCA_BUILD_BENCH "Build the C++ benchmarks in bench/" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(Pi2kccaDependencies)

# The core: one header and one source per concept; sources are picked up by glob so
# that adding a concept does not touch this file.
file(GLOB PI2KCCA_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/*.cpp")
add_library(pi2kcca STATIC ${PI2KCCA_SOURCES})
add_library(pi2kcca::pi2kcca ALIAS pi2kcca)
target_include_directories(pi2kcca PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(pi2kcca PUBLIC Eigen3::Eigen PRIVATE pi2kcca_orocos_kdl urdfdom::urdfdom_model)
target_compile_options(pi2kcca PRIVATE -Wall -Wextra)

if(PI2KCCA_BUILD_PYTHON)
  add_subdirectory(cpp/bindings)
else()
  include(Pi2kccaInstall)
endif()

if(PI2KCCA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(cpp/tests)
endif()

if(PI2KCCA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
