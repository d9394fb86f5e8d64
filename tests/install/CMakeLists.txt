# An outside project using the installed libraries: what a user's project does.
cmake_minimum_required(VERSION 3.22)
project(ala_outside_example LANGUAGES CXX)
find_package(ala 0.1 CONFIG REQUIRED)
add_executable(outside_example outside_example.cpp)
target_link_libraries(outside_example PRIVATE ala::lighting)
