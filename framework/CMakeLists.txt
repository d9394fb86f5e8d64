# The agent runtime. Nothing in here knows about light, rays or images.
file(GLOB_RECURSE FRAMEWORK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ala_framework STATIC ${FRAMEWORK_SOURCES})
target_include_directories(ala_framework PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ala_framework PUBLIC TBB::tbb nlohmann_json::nlohmann_json Boost::boost
                                           flann_headers)
