# Benchmarks: one executable per bench_<name>.cpp. Not part of the test verdict.
file(GLOB PI2KCCA_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(source ${PI2KCCA_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pi2kcca::pi2kcca)
  target_compile_definitions(${name} PRIVATE PI2KCCA_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots")
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endforeach()
# KDL's solvers alone, the peer of the core's one-pass kinematics, on the core's own KDL
# chain: this one sees the core's private headers and KDL.
target_include_directories(bench_kdl PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)
target_link_libraries(bench_kdl PRIVATE pi2kcca_orocos_kdl)
# The learner's bench times the core's basis product (a private header) beside Eigen's.
target_include_directories(bench_learner PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)
# Not a case of the interleaved table (its sweep to n = 2000 takes minutes): built beside
# the benches, run by hand (bench/README.md).
add_executable(kcca_growth kcca_growth.cpp)
target_link_libraries(kcca_growth PRIVATE pi2kcca::pi2kcca)
target_compile_options(kcca_growth PRIVATE -Wall -Wextra)
