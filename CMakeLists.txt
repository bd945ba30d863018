cmake_minimum_required(VERSION 3.25)
project(deckloc VERSION 0.1.0 LANGUAGES CXX)

# One build for the whole service. Each top-level folder is one library target; dependencies
# point one way: firmware_app -> {drivers, sim_hal, estimation} -> hal. estimation/ sees no HAL.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(DECKLOC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DECKLOC_WERROR "Treat compiler warnings as errors" OFF)
option(DECKLOC_BUILD_TESTS "Build the test suite" ON)
option(DECKLOC_BUILD_BENCHMARKS "Build the benchmarks" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Warnings apply to project code only; imported targets (OpenCV, Ceres, Eigen) are system includes.
add_library(deckloc_warnings INTERFACE)
target_compile_options(deckloc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(DECKLOC_WERROR)
  target_compile_options(deckloc_warnings INTERFACE -Werror)
endif()
if(DECKLOC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
find_package(Ceres 2 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(ccd REQUIRED)
find_package(embree 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)

# All project includes are written relative to the repository root: #include "hal/clock.hpp".
set(DECKLOC_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(hal)
add_subdirectory(estimation)
add_subdirectory(drivers)
add_subdirectory(sim_hal)
add_subdirectory(firmware_app)

if(DECKLOC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
