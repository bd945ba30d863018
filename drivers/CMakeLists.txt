# Real-hardware backends behind hal/: the POSIX clock, SocketCAN, lidar packet decoding, cameras.
file(GLOB_RECURSE DECKLOC_DRIVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(deckloc_drivers STATIC ${DECKLOC_DRIVERS_SOURCES})
target_link_libraries(deckloc_drivers PUBLIC deckloc_hal Threads::Threads PRIVATE deckloc_warnings)
