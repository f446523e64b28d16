# Wires the modules, in layers that depend one way: sim → manoeuvres → capture, report → batch, tune, play → cli.
add_subdirectory(sim)
add_subdirectory(manoeuvres)
add_subdirectory(capture)
add_subdirectory(report)
add_subdirectory(batch)
add_subdirectory(tune)
add_subdirectory(play)
add_subdirectory(cli)
