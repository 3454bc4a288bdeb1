# The firmware-in-the-loop harness (host, C++17, libsimavr). Built by extras/firmware/run into
# build/firmware/harness. Links the virtual robot (extras/sim, target encoderless_sim) when it exists.
cmake_minimum_required(VERSION 3.16)
project(EncoderlessFirmwareHarness CXX)

get_filename_component(EL_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(EL_WARNINGS -Wall -Wextra -Werror)

find_path(SIMAVR_INCLUDE_DIR sim_avr.h PATH_SUFFIXES simavr REQUIRED)
find_library(SIMAVR_LIBRARY simavr REQUIRED)

add_executable(el-firmware-harness
  harness/main.cpp
  harness/avr_harness.cpp
  harness/pin_map.cpp)
set_target_properties(el-firmware-harness PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(el-firmware-harness PRIVATE
  harness "${EL_ROOT}/extras/sim" "${EL_ROOT}/test" "${EL_ROOT}/src")
target_include_directories(el-firmware-harness SYSTEM PRIVATE "${SIMAVR_INCLUDE_DIR}")
target_compile_options(el-firmware-harness PRIVATE ${EL_WARNINGS})
target_link_libraries(el-firmware-harness PRIVATE "${SIMAVR_LIBRARY}")
