# The NEAT core as someone else's program uses it: install it from BUILD_DIR (component neat)
# into WORK, configure and build host/neat/examples/consumer against the installed package with
# find_package(neatpilot_neat), and run it. Run with cmake -D... -P; every step is a process
# started with an argument list.
foreach(v BUILD_DIR SOURCE_DIR WORK GENERATOR CXX)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "consumer test: ${v} is not set")
  endif()
endforeach()

function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer test: ${what} failed (${rc})\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok\n${out}")
endfunction()

file(REMOVE_RECURSE "${WORK}")
step("install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --component neat
     --prefix "${WORK}/prefix")
step("configure" "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/host/neat/examples/consumer"
     -B "${WORK}/build" -G "${GENERATOR}" "-DCMAKE_CXX_COMPILER=${CXX}"
     "-DCMAKE_PREFIX_PATH=${WORK}/prefix" -DCMAKE_BUILD_TYPE=Release)
step("build" "${CMAKE_COMMAND}" --build "${WORK}/build")
step("run" "${WORK}/build/neat_consumer")
