find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
# One binding file per concept (bind_<concept>.cpp), joined in module.cpp.
file(GLOB PI2KCCA_BINDING_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
pybind11_add_module(_core ${PI2KCCA_BINDING_SOURCES})
target_link_libraries(_core PRIVATE pi2kcca::pi2kcca)
# The core's internal headers that the bindings' hot loops share (fixed_dofs.hpp).
target_include_directories(_core PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)
target_compile_options(_core PRIVATE -Wall -Wextra)
install(TARGETS _core LIBRARY DESTINATION pi2kcca COMPONENT python)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/robots/ DESTINATION pi2kcca/robots COMPONENT python
  FILES_MATCHING PATTERN "*.urdf")
