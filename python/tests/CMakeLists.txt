# The Python tests (pytest, run by the interpreter the module was built for), one ctest test per
# file, labelled `python`: PYTHONPATH points at the package in the build tree, ALA_PROGRAM at the
# `ala` program the tests compare the module with.
file(GLOB ALA_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test ${ALA_PYTHON_TESTS})
  get_filename_component(name ${test} NAME_WE)
  string(REGEX REPLACE "^test_" "" name ${name})
  add_test(NAME Python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test}
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(Python.${name} PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;ALA_PROGRAM=$<TARGET_FILE:ala>;ALA_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
