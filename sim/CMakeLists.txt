# sim/: MuJoCo composes the planner and the controller into flights. One library per role; each
# links only the roles below it, so CMake enforces the direction docs/ARCHITECTURE.md draws:
#   app -> montecarlo -> loop -> {core, sensors} -> scenario -> {planner, controller}
#   app -> render -> loop
# No mjModel/mjData type leaves sim/; only scenario/config.cc sees yaml-cpp.

# quadloop_sim_<role>(ROLE SOURCES ... LIBS ...): the library of one sim/ role.
function(quadloop_sim_library role)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_library(quadloop_sim_${role} STATIC ${ARG_SOURCES})
  add_library(quadloop::sim_${role} ALIAS quadloop_sim_${role})
  target_include_directories(quadloop_sim_${role} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(quadloop_sim_${role} PUBLIC ${ARG_LIBS})
endfunction()

add_subdirectory(scenario)
add_subdirectory(core)
add_subdirectory(sensors)
add_subdirectory(loop)
add_subdirectory(render)
add_subdirectory(montecarlo)
add_subdirectory(app)
