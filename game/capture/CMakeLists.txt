# Frames of a run: simulation state → render::FrameSnapshot each frame, PNG/MP4 capture, two runs side by side. Links manoeuvres and render.
pkg_check_modules(CAPTURE_GLES REQUIRED IMPORTED_TARGET glesv2)  # side_by_side.cpp clears the label band
file(GLOB CAPTURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(esplab_capture STATIC ${CAPTURE_SOURCES})
target_link_libraries(esplab_capture PUBLIC esplab_manoeuvres esplab_render PRIVATE esplab_warnings PkgConfig::CAPTURE_GLES)
