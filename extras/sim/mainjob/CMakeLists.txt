# The simulator's main job (extras/sim/run): programs that link one sketch, unchanged, with the
# native Arduino runtime (extras/sim/arduino) and the virtual robot (extras/sim), plus the scripted
# operator and the thesis's metrics. Standalone: cmake -S extras/sim/mainjob -B build/sim-native
cmake_minimum_required(VERSION 3.16)
project(EncoderlessMainJob CXX)

get_filename_component(EL_JOB_DIR "${CMAKE_CURRENT_SOURCE_DIR}" ABSOLUTE)
get_filename_component(EL_ROOT "${EL_JOB_DIR}/../../.." ABSOLUTE)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
if(NOT TARGET encoderless_arduino_sim)
  add_subdirectory("${EL_ROOT}/extras/sim/arduino" arduino)
endif()
set(EL_SELFCAL_SKETCH "${EL_ROOT}/examples/SelfCalibrate" CACHE PATH "the SelfCalibrate sketch folder")

add_library(el_mainjob STATIC session.cpp metrics.cpp jobs.cpp selfcal_job.cpp population.cpp irfit_job.cpp
            openloop_job.cpp)
target_link_libraries(el_mainjob PUBLIC encoderless_arduino_sim encoderless_sim)
target_compile_options(el_mainjob PRIVATE -Wall -Wextra -Werror)
set_target_properties(el_mainjob PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS ON)

# el_job(TARGET SKETCH_DIR MAIN [DEFINES...]): the sketch's .ino as one C++ file after
# #include <Arduino.h>, with a job's main.
function(el_job target dir main)
  get_filename_component(name "${dir}" NAME)
  set(wrapper "${CMAKE_CURRENT_BINARY_DIR}/${target}.sketch.cpp")
  file(GENERATE OUTPUT "${wrapper}" CONTENT "#include <Arduino.h>\n#include \"${dir}/${name}.ino\"\n")
  add_executable(${target} "${wrapper}" "${EL_JOB_DIR}/${main}")
  target_link_libraries(${target} PRIVATE el_mainjob)
  target_compile_definitions(${target} PRIVATE ${ARGN})
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  set_target_properties(${target} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS ON)
endfunction()

el_job(main_job "${EL_SELFCAL_SKETCH}" main_selfcal.cpp)
el_job(main_job_thesis "${EL_SELFCAL_SKETCH}" main_selfcal.cpp SELFCALIBRATE_THESIS=1)
el_job(irfit_job "${EL_ROOT}/examples/IrSensorFit" main_irfit.cpp)
el_job(openloop_job "${EL_ROOT}/extras/sim/sketches/OpenLoopWallBounce" main_openloop.cpp)
