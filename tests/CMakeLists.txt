find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest executable per top-level module, mirroring the source tree, plus `project`
# (checks of the tree itself: the layering of the includes).
set(framework_TEST_LIBS ala_framework ala_example_sir)
set(lighting_TEST_LIBS ala_lighting)
set(project_TEST_LIBS)
foreach(module framework lighting project)
  file(GLOB_RECURSE ${module}_TEST_SOURCES CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(${module}_TEST_SOURCES)
    add_executable(${module}_tests ${${module}_TEST_SOURCES})
    target_link_libraries(${module}_tests PRIVATE ${${module}_TEST_LIBS} ala_build_options GTest::gtest
                                                  GTest::gtest_main)
    target_include_directories(${module}_tests PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_options(${module}_tests PRIVATE ${ALA_WARNINGS})
    target_compile_definitions(${module}_tests PRIVATE
      ALA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ALA_BINARY_DIR="${PROJECT_BINARY_DIR}")
    if(module STREQUAL "lighting")
      add_dependencies(${module}_tests ala)  # the CLI tests run the real program
    endif()
    gtest_discover_tests(${module}_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
                         DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# Runs over several ranks (tests/mpi/): only when the build has MPI and mpiexec is there, so
# that a machine without them skips these tests visibly (they are not registered) rather than
# passing them. Each test launches `mpiexec -np 2` itself, with Open MPI's run-as-root variables
# in its own command line (tests/mpi/render_ranks_test.cpp).
if(ALA_MPI AND MPIEXEC_EXECUTABLE)
  file(GLOB MPI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*_test.cpp)
  add_executable(mpi_tests ${MPI_TEST_SOURCES})
  target_link_libraries(mpi_tests PRIVATE ala_lighting ala_build_options GTest::gtest GTest::gtest_main)
  target_include_directories(mpi_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(mpi_tests PRIVATE ${ALA_WARNINGS})
  target_compile_definitions(mpi_tests PRIVATE ALA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             ALA_BINARY_DIR="${PROJECT_BINARY_DIR}" ALA_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(mpi_tests ala)
  gtest_discover_tests(mpi_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600)
else()
  message(STATUS "ala: the Mpi.* tests are not registered (no MPI in this build, or no mpiexec)")
endif()

# The benchmarks' pieces (reference floor, curve reading, refusal): fast tests on synthetic
# data; the benchmarks themselves stay out of the suite (ala-bench).
file(GLOB BENCH_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*_test.cpp)
if(BENCH_TEST_SOURCES)
  add_executable(bench_tests ${BENCH_TEST_SOURCES})
  target_link_libraries(bench_tests PRIVATE ala_bench_lib ala_build_options GTest::gtest GTest::gtest_main)
  target_compile_options(bench_tests PRIVATE ${ALA_WARNINGS})
  target_compile_definitions(bench_tests PRIVATE ALA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(bench_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endif()

# Fuzz targets and the replay of their seed corpus (docs/reliability.md).
add_subdirectory(fuzz)

# The ThreadSanitizer build's canary (docs/reliability.md, "Sanitizers").
if(ALA_TSAN)
  add_subdirectory(sanitizers)
endif()

# Formatting: every C++ file of the tree as the project's .clang-format wants it.
find_program(CLANG_FORMAT NAMES clang-format clang-format-14)
if(CLANG_FORMAT)
  add_test(NAME Format.ClangFormat
           COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/project/check_format.cmake)
endif()

# Two outside projects (tests/install/ and the tutorial's framework/examples/cxx/) configured and
# built against an installed tree with find_package(ala CONFIG): the export rules, the package
# file and the installed headers work, and the C++ route of docs/framework.md builds and runs.
add_test(NAME Install.OutsideProjectBuildsAgainstTheInstalledTree
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install
                 -DTUTORIAL_DIR=${PROJECT_SOURCE_DIR}/framework/examples/cxx
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/install-test -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 "-DPYTHON=$<$<BOOL:${ALA_PYTHON}>:${Python3_EXECUTABLE}>" -DPYTHON_DIR=${ALA_PYTHON_INSTALL_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run.cmake)
set_tests_properties(Install.OutsideProjectBuildsAgainstTheInstalledTree PROPERTIES TIMEOUT 600)
