# Wires the modules: fixed-step loop, drivers, manoeuvres, metrics, reports and the CLI.
file(GLOB GAME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM GAME_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # track-image drawing (game/track_image.cpp)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)  # compare plots (game/plots.cpp)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)    # MATLAB .mat files (game/mat_writer.cpp)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)  # lap book (game/lap_book.cpp)
add_library(esplab_game STATIC ${GAME_SOURCES})
target_include_directories(esplab_game PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(esplab_game PUBLIC esplab_physics esplab_esp esplab_tracks esplab_input
  CLI11::CLI11 PRIVATE esplab_warnings PkgConfig::CAIRO PkgConfig::PLPLOT PkgConfig::MATIO PkgConfig::SQLITE3)
target_compile_definitions(esplab_game PUBLIC ESPLAB_VERSION="${PROJECT_VERSION}")

add_executable(esplab main.cpp)
target_link_libraries(esplab PRIVATE esplab_game esplab_warnings)
# The CLI lives at build/esplab.
set_target_properties(esplab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
