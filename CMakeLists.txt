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
option(PI2KCCA_NATIVE "Optimise for this machine's CPU (-march=native)" ON)

# The extension (pip) and the test build (ctest) compile the same core sources in two build
# folders: with ccache the second compile is a cache hit. The base dir makes the cached
# commands relative to the checkout, so that sibling build folders and other clones share them.
find_program(PI2KCCA_CCACHE ccache)
if(PI2KCCA_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CMAKE_COMMAND};-E;env;CCACHE_BASEDIR=${CMAKE_CURRENT_SOURCE_DIR};CCACHE_NOHASHDIR=1;${PI2KCCA_CCACHE}")
endif()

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
target_link_libraries(pi2kcca PUBLIC Eigen3::Eigen PRIVATE pi2kcca_orocos_kdl urdfdom::urdfdom_model Spectra::Spectra)
target_compile_options(pi2kcca PRIVATE -Wall -Wextra)
if(PI2KCCA_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native PI2KCCA_HAS_MARCH_NATIVE)
  check_cxx_compiler_flag(-mno-avx512f PI2KCCA_HAS_NO_AVX512)
  if(PI2KCCA_HAS_MARCH_NATIVE)
    # AVX2/FMA roughly halve the rollout and KCCA times. AVX-512 is left out: it gains
    # little at these sizes and GCC 12 warns falsely inside Eigen with it. Eigen's
    # alignment stays at 16 bytes so that Eigen objects allocated here and freed inside
    # KDL (built without AVX) agree on the allocator; every user of the target gets the
    # same definitions.
    target_compile_options(pi2kcca PUBLIC -march=native
                           $<$<BOOL:${PI2KCCA_HAS_NO_AVX512}>:-mno-avx512f>)
    target_compile_definitions(pi2kcca PUBLIC EIGEN_MAX_ALIGN_BYTES=16)
    # Element-wise loops get a second, AVX-512 copy chosen at load time where the CPU has
    # it (cpp/src/wide_vector_clones.hpp): the same bits, twice the lanes.
    target_compile_definitions(pi2kcca PRIVATE PI2KCCA_WIDE_CLONES)
  endif()
endif()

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
