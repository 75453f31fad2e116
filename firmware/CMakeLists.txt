# The bare-metal test firmware: the header-only mixer on a Cortex-M4F, mixing fixed test
# vectors through one generated table (tests/test_firmware.py builds it for quad_x, fx6,
# octa_x and nfx6 and runs it under qemu-system-arm -machine mps2-an386).
#   cmake -S firmware -B build-fw -G Ninja \
#         -DCMAKE_TOOLCHAIN_FILE=firmware/toolchain/cortex-m4f.cmake \
#         -DMIXER_TABLES_HEADER=/path/octa_x.hpp -DMIXER_TABLES=mixer_tables::octa_x::tables
cmake_minimum_required(VERSION 3.18)
project(mixer_firmware LANGUAGES CXX)

set(MIXER_TABLES_HEADER "" CACHE FILEPATH "a header written by mixer-py generate --format cpp")
set(MIXER_TABLES "" CACHE STRING "the constexpr tables in it, e.g. mixer_tables::octa_x::tables")
set(MIXER_OPTIMIZE "-O2" CACHE STRING "optimization flag of the firmware")
set(MIXER_ALGORITHM "" CACHE STRING "Clip, Px4, Px4Ca or Prioritized: link that one alone")
if(NOT MIXER_TABLES_HEADER OR NOT MIXER_TABLES)
  message(FATAL_ERROR "set MIXER_TABLES_HEADER and MIXER_TABLES")
endif()
find_path(EIGEN3_INCLUDE NAMES Eigen/Core PATHS /usr/include/eigen3 NO_CMAKE_FIND_ROOT_PATH)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS ON)  # gnu++17, as firmware projects build (PX4 does)

add_executable(mix_vectors.elf src/startup.cpp src/mix_vectors.cpp)
target_include_directories(mix_vectors.elf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../cpp/include
                           ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/../cpp/tests)
target_include_directories(mix_vectors.elf SYSTEM PRIVATE ${EIGEN3_INCLUDE})
target_compile_definitions(mix_vectors.elf PRIVATE MIXER_TARGET "MIXER_TABLES=${MIXER_TABLES}")
if(MIXER_ALGORITHM)
  target_compile_definitions(mix_vectors.elf PRIVATE "MIXER_ALGORITHM=${MIXER_ALGORITHM}")
endif()
target_compile_options(mix_vectors.elf PRIVATE ${MIXER_OPTIMIZE} -Wall -Wextra -Wpedantic -Werror
                       -include ${MIXER_TABLES_HEADER} -fstack-usage)
target_link_options(mix_vectors.elf PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld
                    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/mix_vectors.map)
