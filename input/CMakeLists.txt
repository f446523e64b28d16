file(GLOB INPUT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(esplab_input STATIC ${INPUT_SOURCES})
target_include_directories(esplab_input PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(esplab_input PUBLIC esplab_common PRIVATE esplab_warnings)
