cmake_minimum_required(VERSION 3.18)
project(mixer_py LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The header-only mixer: what firmware links.
add_library(mixer INTERFACE)
target_include_directories(mixer INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/cpp/include)
target_link_libraries(mixer INTERFACE Eigen3::Eigen)
target_compile_features(mixer INTERFACE cxx_std_17)

if(SKBUILD)
  find_package(Python REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/src/bindings/*.cpp)
  pybind11_add_module(_core MODULE ${BINDING_SOURCES})
  target_link_libraries(_core PRIVATE mixer)
  target_compile_options(_core PRIVATE -Wall -Wextra -Wpedantic -Werror)
  install(TARGETS _core DESTINATION mixer_py)
endif()
