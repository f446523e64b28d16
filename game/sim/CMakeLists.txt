# One run: the fixed-step simulation, its result, the Bullet-free Driver interface and the drivers. Links physics, esp, tracks, input (and input/evdev for recorded devices) only.
file(GLOB SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(esplab_sim STATIC ${SIM_SOURCES})
target_link_libraries(esplab_sim PUBLIC esplab_physics esplab_esp esplab_tracks esplab_input esplab_input_evdev PRIVATE esplab_warnings)
