# Off-screen rendering (OSMesa/EGL), the chase camera, video writers, flight videos.
quadloop_sim_library(render
  SOURCES renderer.cc render_context.cc video_writer.cc flight_video.cc chase_camera.cc
  LIBS quadloop::sim_loop quadloop::sim_core quadloop::sim_sensors Threads::Threads)
include(${CMAKE_CURRENT_SOURCE_DIR}/render.cmake)
