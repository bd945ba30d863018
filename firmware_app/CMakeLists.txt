# The service: configuration, the static task table and real-time loop, outputs, commands.
# Everything except main() is a library so the tests can drive it.
file(GLOB_RECURSE DECKLOC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM DECKLOC_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(deckloc_app STATIC ${DECKLOC_APP_SOURCES})
target_compile_definitions(deckloc_app PUBLIC DECKLOC_SOURCE_DIR="${DECKLOC_ROOT}" DECKLOC_VERSION="${PROJECT_VERSION}")
target_link_libraries(deckloc_app
  PUBLIC deckloc_hal deckloc_drivers deckloc_sim_hal deckloc_estimation yaml-cpp nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE deckloc_warnings)

add_executable(deckloc main.cpp)
target_link_libraries(deckloc PRIVATE deckloc_app deckloc_warnings)
