# ala-bench: one program, one subcommand per benchmark; kept out of the test suite.
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ala-bench ${BENCH_SOURCES})
target_link_libraries(ala-bench PRIVATE ala_lighting CLI11::CLI11)
target_include_directories(ala-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(ala-bench PRIVATE ${ALA_WARNINGS})
set_target_properties(ala-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
