cmake_minimum_required(VERSION 3.22)
project(mcswift VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(MCSWIFT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MCSWIFT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MCSWIFT_FUZZ "Build the libFuzzer targets (clang; instruments everything)" OFF)

if(MCSWIFT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MCSWIFT_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency is a Debian 12 package; scripts/setup.sh installs them.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(NLopt REQUIRED)

# Warnings for our own targets only.
add_library(mcswift_warnings INTERFACE)
target_compile_options(mcswift_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion)

add_compile_definitions(MCSWIFT_VERSION="${PROJECT_VERSION}")

add_subdirectory(model)
add_subdirectory(data)
add_subdirectory(footprints)
add_subdirectory(fit)
add_subdirectory(diagnosis)
add_subdirectory(synth)
add_subdirectory(reports)
add_subdirectory(app)
if(MCSWIFT_FUZZ)
  add_subdirectory(fuzz)
endif()

if(MCSWIFT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(MCSWIFT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
