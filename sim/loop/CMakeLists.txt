# The closed loop of one flight (scan -> map -> plan -> reference -> thrust -> physics) and its files.
quadloop_sim_library(loop
  SOURCES authority_report.cc closed_loop.cc crash_cause.cc field_of_view.cc flight_io.cc
    funnel_analysis.cc smoothness.cc
  LIBS quadloop::sim_core quadloop::sim_sensors quadloop::planner quadloop::controller)
