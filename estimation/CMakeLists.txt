# Pure algorithms: no HAL, no threads, no files, no clocks. Everything here is testable alone.
file(GLOB_RECURSE DECKLOC_ESTIMATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(deckloc_estimation STATIC ${DECKLOC_ESTIMATION_SOURCES})
target_include_directories(deckloc_estimation PUBLIC ${DECKLOC_ROOT})
target_include_directories(deckloc_estimation SYSTEM PUBLIC ${NANOFLANN_INCLUDE_DIR})
target_link_libraries(deckloc_estimation
  PUBLIC Eigen3::Eigen Ceres::ceres opencv_core opencv_imgproc opencv_features2d opencv_calib3d
  PRIVATE deckloc_warnings)
