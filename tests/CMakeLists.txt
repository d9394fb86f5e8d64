find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest executable per top-level module, mirroring the source tree.
foreach(module framework lighting)
  file(GLOB_RECURSE ${module}_TEST_SOURCES CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(${module}_TEST_SOURCES)
    add_executable(${module}_tests ${${module}_TEST_SOURCES})
    target_link_libraries(${module}_tests PRIVATE ala_${module} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${module}_tests PRIVATE
      ALA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ALA_BINARY_DIR="${PROJECT_BINARY_DIR}")
    if(module STREQUAL "lighting")
      add_dependencies(${module}_tests ala)  # the CLI tests run the real program
    endif()
    gtest_discover_tests(${module}_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
                         DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# The benchmarks' pieces (reference floor, curve reading, refusal): fast tests on synthetic
# data; the benchmarks themselves stay out of the suite (ala-bench).
file(GLOB BENCH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_test.cpp)
if(BENCH_TEST_SOURCES)
  add_executable(bench_tests ${BENCH_TEST_SOURCES})
  target_link_libraries(bench_tests PRIVATE ala_bench_lib GTest::gtest GTest::gtest_main)
  target_compile_definitions(bench_tests PRIVATE ALA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(bench_tests WORKING_DIRECTORY ${PROJECT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endif()
