# The virtual GNBot (host only, C++17): the static library encoderless_sim (world, servo, IR and
# MPU6050 models, robot files, RobotBoard, recording and SVG plots, fidelity experiments), the
# executables `fidelity` and `sim_bench`, and the simulator's doctest suites (test/*_test.cpp).
# Used from test/CMakeLists.txt (add_subdirectory) or standalone: cmake -S extras/sim -B build/sim
cmake_minimum_required(VERSION 3.16)
project(EncoderlessSim CXX)

get_filename_component(EL_SIM_DIR "${CMAKE_CURRENT_SOURCE_DIR}" ABSOLUTE)
get_filename_component(EL_ROOT "${EL_SIM_DIR}/../.." ABSOLUTE)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
if(NOT TARGET doctest::doctest)
  find_package(doctest 2.4 REQUIRED CONFIG)
endif()
enable_testing()
set(EL_SIM_WARNINGS -Wall -Wextra -Werror)

file(GLOB EL_SIM_SOURCES CONFIGURE_DEPENDS
  "${EL_SIM_DIR}/*.cpp" "${EL_SIM_DIR}/models/*.cpp" "${EL_SIM_DIR}/fidelity/*.cpp")
add_library(encoderless_sim STATIC ${EL_SIM_SOURCES})
target_include_directories(encoderless_sim PUBLIC "${EL_SIM_DIR}" "${EL_ROOT}/src" "${EL_ROOT}/test")
target_compile_options(encoderless_sim PRIVATE ${EL_SIM_WARNINGS})
target_compile_definitions(encoderless_sim PUBLIC
  EL_SIM_DIR="${EL_SIM_DIR}" EL_SIM_GNBOT_DATA_DIR="${EL_ROOT}/extras/data/gnbot")
set_target_properties(encoderless_sim PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)

foreach(app fidelity sim_bench)
  add_executable(${app} "${EL_SIM_DIR}/apps/${app}_main.cpp")
  target_link_libraries(${app} PRIVATE encoderless_sim)
  target_compile_options(${app} PRIVATE ${EL_SIM_WARNINGS})
  # In bin/, so a build directory named build/sim can also hold the plots in build/sim/fidelity.
  set_target_properties(${app} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
                                          RUNTIME_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/bin")
endforeach()

# Tests: one executable per file; main from the parent's el_doctest_main when there is one.
if(TARGET el_doctest_main)
  set(EL_SIM_TEST_MAIN $<TARGET_OBJECTS:el_doctest_main>)
else()
  add_library(el_sim_doctest_main OBJECT "${EL_SIM_DIR}/test/doctest_main.cpp")
  target_link_libraries(el_sim_doctest_main PUBLIC doctest::doctest)
  set(EL_SIM_TEST_MAIN $<TARGET_OBJECTS:el_sim_doctest_main>)
endif()
file(GLOB EL_SIM_TESTS CONFIGURE_DEPENDS "${EL_SIM_DIR}/test/*_test.cpp")
foreach(src ${EL_SIM_TESTS})
  get_filename_component(name "${src}" NAME_WE)
  set(t "sim_${name}")
  add_executable(${t} ${src} ${EL_SIM_TEST_MAIN})
  target_link_libraries(${t} PRIVATE doctest::doctest encoderless_sim)
  target_compile_options(${t} PRIVATE ${EL_SIM_WARNINGS})
  target_compile_definitions(${t} PRIVATE EL_DATA_DIR="${EL_ROOT}/extras/data"
                                          EL_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/out")
  set_target_properties(${t} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  add_test(NAME ${t} COMMAND ${t})
endforeach()
