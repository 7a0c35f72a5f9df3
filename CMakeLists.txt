cmake_minimum_required(VERSION 3.20)
project(quadloop VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(QUADLOOP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(QUADLOOP_BUILD_TESTS "Build the gtest suite" ON)

add_compile_options(-Wall -Wextra)
if(QUADLOOP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# Debian's mujoco CMake package names a missing qhull include dir; use the library directly.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
add_library(quadloop_mujoco INTERFACE)
target_include_directories(quadloop_mujoco INTERFACE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(quadloop_mujoco INTERFACE ${MUJOCO_LIBRARY})
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Module libraries. Dependency direction: tools -> sim -> {planner, controller}.
add_subdirectory(planner)
add_subdirectory(controller)
add_subdirectory(sim)
add_subdirectory(tools)

if(QUADLOOP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(test)
endif()
