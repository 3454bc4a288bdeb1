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

set(EL_HARNESS_SOURCES harness/main.cpp harness/avr_harness.cpp harness/pin_map.cpp)
# The virtual robot, when the simulator is there (its tests are not built here: only the targets
# the harness needs are, `cmake --build ... --target el-firmware-harness`).
# EL_SIM_PREBUILT=<libencoderless_sim.a> links one the native test build just made from the same
# tree instead of compiling the simulator again (test/stages/60-firmware.sh does that).
set(EL_SIM_PREBUILT "" CACHE FILEPATH "prebuilt libencoderless_sim.a (empty: build extras/sim here)")
if(EXISTS "${EL_ROOT}/extras/sim/robot_board.h" AND NOT EL_FIRMWARE_NO_ROBOT)
  if(EL_SIM_PREBUILT)
    add_library(encoderless_sim STATIC IMPORTED)
    set_target_properties(encoderless_sim PROPERTIES
      IMPORTED_LOCATION "${EL_SIM_PREBUILT}"
      INTERFACE_INCLUDE_DIRECTORIES "${EL_ROOT}/extras/sim;${EL_ROOT}/src;${EL_ROOT}/test"
      INTERFACE_COMPILE_DEFINITIONS
        "EL_SIM_DIR=\"${EL_ROOT}/extras/sim\";EL_SIM_GNBOT_DATA_DIR=\"${EL_ROOT}/extras/data/gnbot\"")
  else()
    add_subdirectory("${EL_ROOT}/extras/sim" sim EXCLUDE_FROM_ALL)
  endif()
  list(APPEND EL_HARNESS_SOURCES harness/robot_board_factory.cpp)
  set(EL_HAVE_ROBOT ON)
endif()
add_executable(el-firmware-harness ${EL_HARNESS_SOURCES})
set_target_properties(el-firmware-harness PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(el-firmware-harness PRIVATE
  harness "${EL_ROOT}/extras/sim" "${EL_ROOT}/test" "${EL_ROOT}/src")
target_include_directories(el-firmware-harness SYSTEM PRIVATE "${SIMAVR_INCLUDE_DIR}")
target_compile_options(el-firmware-harness PRIVATE ${EL_WARNINGS})
target_link_libraries(el-firmware-harness PRIVATE "${SIMAVR_LIBRARY}")
if(EL_HAVE_ROBOT)
  target_link_libraries(el-firmware-harness PRIVATE encoderless_sim)
  target_compile_definitions(el-firmware-harness PRIVATE EL_HAVE_ROBOT_BOARD=1)
endif()

# Prints the calibration record in an EEPROM image (for comparing runs).
add_executable(el-calib-dump harness/calib_dump.cpp)
set_target_properties(el-calib-dump PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(el-calib-dump PRIVATE "${EL_ROOT}/src" "${EL_ROOT}/test")
target_compile_options(el-calib-dump PRIVATE ${EL_WARNINGS})
