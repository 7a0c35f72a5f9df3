# quadloop_controller: position and attitude loops, mixer, linear model, funnels. Eigen only.
file(GLOB QUADLOOP_CONTROLLER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadloop_controller STATIC ${QUADLOOP_CONTROLLER_SOURCES})
add_library(quadloop::controller ALIAS quadloop_controller)
target_include_directories(quadloop_controller PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadloop_controller PUBLIC Eigen3::Eigen)
