# FullCycle: full-stage adversarial robustness evaluation of deep RL agents on a native highway-v0.
cmake_minimum_required(VERSION 3.25)
project(fullcycle VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FULLCYCLE_WERROR "Treat compiler warnings as errors" OFF)
option(FULLCYCLE_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})

include(cmake/FullcycleTargets.cmake)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Torch REQUIRED)

add_subdirectory(env)
add_subdirectory(agents)
add_subdirectory(attacks)
add_subdirectory(lib)
add_subdirectory(apps)

if(FULLCYCLE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()

# The binaries find the shipped configs in <bin>/../share/fullcycle/configs: installed there, and
# linked there in the build tree (whose binaries are in <build>/apps).
install(DIRECTORY configs/ DESTINATION share/fullcycle/configs)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/fullcycle)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/configs ${PROJECT_BINARY_DIR}/share/fullcycle/configs
     SYMBOLIC)
