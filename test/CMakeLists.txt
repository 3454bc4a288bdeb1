# Native build of everything host-side: the doctest suites (unit tests against fakes, in C++11 and
# C++17), the simulator (extras/sim, C++17) and its tests, and the behaviour tests that run library
# components in the virtual robot. test/run drives it; nothing here needs Arduino.
cmake_minimum_required(VERSION 3.16)
project(EncoderlessTests CXX)

get_filename_component(EL_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
find_package(doctest 2.4 REQUIRED CONFIG)
enable_testing()

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(EL_WARNINGS -Wall -Wextra -Werror)

add_library(el_doctest_main OBJECT doctest_main.cpp)
target_link_libraries(el_doctest_main PUBLIC doctest::doctest)
set_target_properties(el_doctest_main PROPERTIES CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)

# test/unit/*_test.cpp: one executable per file and per standard (C++11 and C++17).
file(GLOB EL_UNIT_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp")
foreach(src ${EL_UNIT_TESTS})
  get_filename_component(name "${src}" NAME_WE)
  foreach(std 11 17)
    set(t "${name}_cxx${std}")
    add_executable(${t} ${src} $<TARGET_OBJECTS:el_doctest_main>)
    target_include_directories(${t} PRIVATE "${EL_ROOT}/src" "${EL_ROOT}/test")
    target_link_libraries(${t} PRIVATE doctest::doctest)
    target_compile_options(${t} PRIVATE ${EL_WARNINGS})
    target_compile_definitions(${t} PRIVATE EL_DATA_DIR="${EL_ROOT}/extras/data")
    set_target_properties(${t} PROPERTIES CXX_STANDARD ${std} CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
    add_test(NAME ${t} COMMAND ${t})
  endforeach()
endforeach()

# The simulator and its own tests (extras/sim/CMakeLists.txt), when present.
if(EXISTS "${EL_ROOT}/extras/sim/CMakeLists.txt")
  add_subdirectory("${EL_ROOT}/extras/sim" sim)
endif()
# The native Arduino runtime (the example sketches on the virtual robot) and its tests.
if(EXISTS "${EL_ROOT}/extras/sim/arduino/CMakeLists.txt" AND NOT TARGET encoderless_arduino_sim)
  add_subdirectory("${EL_ROOT}/extras/sim/arduino" arduino)
endif()
# The main job's programs (extras/sim/run; test/stages/70-mainjob.sh runs a short version).
if(EXISTS "${EL_ROOT}/extras/sim/mainjob/CMakeLists.txt" AND EXISTS "${EL_ROOT}/examples/SelfCalibrate/SelfCalibrate.ino")
  add_subdirectory("${EL_ROOT}/extras/sim/mainjob" mainjob)
endif()

# test/behaviour/*_test.cpp: library components driven in the virtual robot (C++17, links the sim).
file(GLOB EL_BEHAVIOUR_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/behaviour/*_test.cpp")
if(EL_BEHAVIOUR_TESTS AND TARGET encoderless_sim)
  foreach(src ${EL_BEHAVIOUR_TESTS})
    get_filename_component(name "${src}" NAME_WE)
    add_executable(${name} ${src})
    target_sources(${name} PRIVATE $<TARGET_OBJECTS:el_doctest_main>)
    target_include_directories(${name} PRIVATE "${EL_ROOT}/src" "${EL_ROOT}/test")
    target_link_libraries(${name} PRIVATE doctest::doctest encoderless_sim)
    target_compile_options(${name} PRIVATE ${EL_WARNINGS})
    target_compile_definitions(${name} PRIVATE EL_DATA_DIR="${EL_ROOT}/extras/data"
                                               EL_OUT_DIR="${CMAKE_BINARY_DIR}/out")
    set_target_properties(${name} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
    add_test(NAME ${name} COMMAND ${name})
  endforeach()
endif()
