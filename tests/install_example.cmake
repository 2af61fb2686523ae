# Installs the build into a scratch prefix, builds examples/ against it and runs both examples
# (the box filter, and the stereo detector on a pair the example renders itself); then checks
# with nm/objdump that the installed libraries export no detail symbol only the tests use.
file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)
function(run_step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "step failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()
run_step(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(schema stereo-result mono-result path course)
  if(NOT EXISTS ${prefix}/share/uavision/contracts/${schema}.schema.json)
    message(FATAL_ERROR "contract ${schema}.schema.json not installed under ${prefix}/share")
  endif()
endforeach()
run_step(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${WORK}/build -DCMAKE_PREFIX_PATH=${prefix}
         -DCMAKE_BUILD_TYPE=Release)
run_step(${CMAKE_COMMAND} --build ${WORK}/build)
run_step(${WORK}/build/uav_example)
if(NOT step_output MATCHES "mean of the filtered image: 100")
  message(FATAL_ERROR "unexpected example output: ${step_output}")
endif()
message(STATUS "example output: ${step_output}")

# The stereo example renders a box whose front is 2.8 m ahead: the nearest obstacle it reports
# must be that box.
run_step(${WORK}/build/uav_stereo_example)
message(STATUS "stereo example output: ${step_output}")
if(NOT step_output MATCHES "nearest obstacle: ([0-9.]+) m")
  message(FATAL_ERROR "the stereo example found no obstacle: ${step_output}")
endif()
if(CMAKE_MATCH_1 LESS 2.5 OR CMAKE_MATCH_1 GREATER 3.1)
  message(FATAL_ERROR "the stereo example's nearest obstacle is at ${CMAKE_MATCH_1} m, not the "
                      "box at 2.8 m: ${step_output}")
endif()

file(GLOB installed_libraries ${prefix}/${LIB_DIR}/libuavision*.a)
run_step(${PYTHON} ${SOURCE_DIR}/tests/install/check_detail_symbols.py ${NM} ${OBJDUMP}
         ${BUILD_DIR}/tests ${installed_libraries})
message(STATUS "${step_output}")
