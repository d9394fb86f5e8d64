cmake_minimum_required(VERSION 3.22)
# C only for FindMPI's C component (the MPI C API, called from C++: framework/distributed/).
project(ala VERSION 0.1 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# --- Dependencies: all from Debian 12 packages (see .ci/setup.sh) ---------------------------
# The same lookups serve the installed package (cmake/alaConfig.cmake.in repeats them).
include(cmake/AlaDependencies.cmake)
include(cmake/AlaLayers.cmake)
include(cmake/AlaPython.cmake)

add_subdirectory(framework)
add_subdirectory(lighting)

add_subdirectory(bench)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# After include(CTest): its tests (python/tests/) are registered with the others.
if(ALA_PYTHON)
  add_subdirectory(python)  # the module `ala` (docs/python.md)
endif()

# --- Install: libraries, headers, the programs, the ALA model, and a CMake package ----------
# find_package(ala CONFIG) then gives ala::framework and ala::lighting (tests/install/ is an
# outside project that the Install.* test builds against an installed tree).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS ${ALA_EXPORTED_TARGETS} EXPORT alaTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ala ala-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY framework lighting DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES lighting/ala/ala_model.json DESTINATION ${CMAKE_INSTALL_DATADIR}/ala)
install(EXPORT alaTargets NAMESPACE ala:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ala)
configure_package_config_file(cmake/alaConfig.cmake.in ${PROJECT_BINARY_DIR}/alaConfig.cmake PATH_VARS CMAKE_INSTALL_DATADIR
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ala)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/alaConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/alaConfig.cmake ${PROJECT_BINARY_DIR}/alaConfigVersion.cmake
              cmake/AlaDependencies.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ala)
