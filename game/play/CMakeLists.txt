# The real-time player (`esplab play`): GLFW window with an EGL GLES 3 context, keyboard and evdev device controls (input/evdev), real-time scheduler, session with restarts, mode switching, best-lap log and ghost. The only library that links GLFW; links capture and report.
pkg_check_modules(PLAY_GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(PLAY_GL REQUIRED IMPORTED_TARGET glesv2)
file(GLOB PLAY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(esplab_play STATIC ${PLAY_SOURCES})
target_link_libraries(esplab_play PUBLIC esplab_capture esplab_report esplab_input_evdev PRIVATE esplab_warnings
  PkgConfig::PLAY_GLFW PkgConfig::PLAY_GL nlohmann_json::nlohmann_json)
