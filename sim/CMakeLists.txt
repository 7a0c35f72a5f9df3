# quadloop_sim: MuJoCo composition, wind, lidar, config loading, closed loop.
file(GLOB QUADLOOP_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadloop_sim STATIC ${QUADLOOP_SIM_SOURCES})
add_library(quadloop::sim ALIAS quadloop_sim)
target_include_directories(quadloop_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadloop_sim PUBLIC quadloop::planner quadloop::controller quadloop_mujoco
                      Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE yaml-cpp)
target_compile_definitions(quadloop_sim PUBLIC
  QUADLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# quadloop_app: the subcommands of the `quadloop` program (CLI11).
file(GLOB QUADLOOP_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cc)
add_library(quadloop_app STATIC ${QUADLOOP_APP_SOURCES})
add_library(quadloop::app ALIAS quadloop_app)
target_link_libraries(quadloop_app PUBLIC quadloop::sim CLI11::CLI11)

# Off-screen rendering back ends (OSMesa, EGL): link lines kept beside the renderer.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/render.cmake)
endif()
