# `compare`: the run matrix, the threaded runner with resume and stop, progress; shards of the matrix (shard.cpp) and their merge (merge.cpp).
file(GLOB BATCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(esplab_batch STATIC ${BATCH_SOURCES})
target_link_libraries(esplab_batch PUBLIC esplab_report PRIVATE esplab_warnings)
