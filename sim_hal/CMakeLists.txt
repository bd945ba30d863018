# The simulator backend behind hal/ and dataset replay/recording in the KITTI layout.
file(GLOB_RECURSE DECKLOC_SIM_HAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(deckloc_sim_hal STATIC ${DECKLOC_SIM_HAL_SOURCES})
target_link_libraries(deckloc_sim_hal
  PUBLIC deckloc_hal Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs ccd embree yaml-cpp
  PRIVATE deckloc_warnings)
