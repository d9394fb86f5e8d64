# Installs the build tree into a fresh prefix, then configures and builds the outside project
# beside this script against it with find_package(ala CONFIG), and runs it. Any step failing
# fails the test (Install.OutsideProjectBuildsAgainstTheInstalledTree). Then the same for the
# framework tutorial's C++ project (TUTORIAL_DIR), whose program must write its CSV. With the
# Python module (PYTHON: its interpreter), the installed package renders the scene from
# PYTHON_DIR under the prefix.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(LAST_OUTPUT "${out}" PARENT_SCOPE)
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j2)
# The installed program finds its ALA model without the source tree (it is built in).
run(${WORK_DIR}/build/outside_example ${SOURCE_DIR}/tiny-box.json)
message(STATUS "${LAST_OUTPUT}")
if(NOT LAST_OUTPUT MATCHES "mean radiance")
  message(FATAL_ERROR "the outside example printed no result")
endif()

run(${CMAKE_COMMAND} -S ${TUTORIAL_DIR} -B ${WORK_DIR}/tutorial -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/tutorial -j2)
run(${WORK_DIR}/tutorial/sir_cxx 5 ${WORK_DIR}/tutorial/sir.csv)
message(STATUS "${LAST_OUTPUT}")
file(STRINGS ${WORK_DIR}/tutorial/sir.csv rows)
list(LENGTH rows count)
if(NOT count EQUAL 7)  # the header, step 0 and steps 1 .. 5
  message(FATAL_ERROR "sir_cxx wrote ${count} lines to sir.csv, expected 7")
endif()

if(PYTHON)  # (lines, not semicolons, between the statements: a semicolon splits a CMake argument)
  run(${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR} ${PYTHON} -c
      "import ala\nr = ala.render(ala.Scene.load('${SOURCE_DIR}/tiny-box.json'), 'path', width=8, height=8, spp=1)\nprint(ala.__file__, r.image.shape)")
  message(STATUS "${LAST_OUTPUT}")
  string(FIND "${LAST_OUTPUT}" "${prefix}/${PYTHON_DIR}/ala/__init__.py (8, 8, 3)" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the installed Python package did not render: ${LAST_OUTPUT}")
  endif()
endif()
