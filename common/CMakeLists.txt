# Header-only helpers shared by every module: file-loading errors and a checked JSON reader.
# No Bullet, no GL: esp/, tracks/ and input/ may use it.
add_library(esplab_common INTERFACE)
target_include_directories(esplab_common INTERFACE ${CMAKE_SOURCE_DIR})
target_link_libraries(esplab_common INTERFACE nlohmann_json::nlohmann_json)
