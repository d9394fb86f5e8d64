# The lighting domain: scene, Embree core, film, integrators, photon maps, ALA.
file(GLOB_RECURSE LIGHTING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER LIGHTING_SOURCES EXCLUDE REGEX "/app/main.cpp$")
add_library(ala_lighting STATIC ${LIGHTING_SOURCES})
target_include_directories(ala_lighting PUBLIC ${PROJECT_SOURCE_DIR})
# The ALA model's absolute path: __FILE__ is relative when ccache's base_dir rewrites the
# compile command, and the model was then looked for relative to the working directory.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/ala/swarm.cpp PROPERTIES COMPILE_DEFINITIONS
                            ALA_DEFAULT_MODEL_FILE="${CMAKE_CURRENT_SOURCE_DIR}/ala/ala_model.json")
target_link_libraries(ala_lighting PUBLIC ala_framework embree TBB::tbb PkgConfig::OIIO
                                          tinyobjloader::tinyobjloader)

add_executable(ala ${CMAKE_CURRENT_SOURCE_DIR}/app/main.cpp)
target_link_libraries(ala PRIVATE ala_lighting CLI11::CLI11)
set_target_properties(ala PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
