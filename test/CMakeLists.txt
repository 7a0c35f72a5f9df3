include(GoogleTest)

# The main() of every sim test: any MuJoCo warning fails the running test.
add_library(quadloop_sim_test_main STATIC sim/mujoco_test_main.cc)
target_include_directories(quadloop_sim_test_main PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadloop_sim_test_main PUBLIC GTest::gtest quadloop_mujoco)

# quadloop_add_test(NAME SOURCES ... LIBS ... [LABELS ...] [MAIN lib]): one gtest binary, its
# tests discovered; MAIN is the library holding main() (default: gtest's).
function(quadloop_add_test name)
  cmake_parse_arguments(ARG "" "MAIN" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_MAIN)
    set(ARG_MAIN GTest::gtest_main)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest ${ARG_MAIN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  # The benchmark maps the repository ships (worlds/maps/README.md).
  target_compile_definitions(${name} PRIVATE QUADLOOP_MAPS_DIR="${PROJECT_SOURCE_DIR}/worlds/maps")
  # One label per test: gtest_discover_tests (CMake 3.25) writes a list-valued LABELS property
  # unquoted into the generated file, where only its first element survives as the label (so a
  # test labelled "sim;loop;long" was not excluded by -LE long). `long` wins; else the last
  # (most specific) label.
  set(labels ${ARG_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  if("long" IN_LIST labels)
    set(labels long)
  else()
    list(GET labels -1 labels)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS "${labels}"
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()

# Every test/<module>/<name>_test.cc becomes one binary linked with its module, and every
# test/sim/<role>/<name>_test.cc one linked with that sim role's library only (a physics test
# links neither the renderer nor the app). Binaries are named <module>_<name> (sim_<name>).
# Files named *_long_test.cc carry the label `long` (statistical runs, excluded from CI's fast set).
function(quadloop_add_module_tests dir module libs main)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cc)
  foreach(src ${tests})
    get_filename_component(stem ${src} NAME_WE)
    set(labels ${module} ${ARGN})
    if(stem MATCHES "_long_test$")
      list(APPEND labels long)
    endif()
    quadloop_add_test(${module}_${stem} SOURCES ${src} LIBS ${libs} LABELS ${labels} MAIN ${main})
    if(module STREQUAL "sim")
      # Tests of the command line run the real program.
      target_compile_definitions(${module}_${stem} PRIVATE QUADLOOP_BINARY="$<TARGET_FILE:quadloop>")
      add_dependencies(${module}_${stem} quadloop)
    endif()
  endforeach()
endfunction()

quadloop_add_module_tests(config config Eigen3::Eigen GTest::gtest_main)
quadloop_add_module_tests(planner planner quadloop::planner GTest::gtest_main)
quadloop_add_module_tests(controller controller quadloop::controller GTest::gtest_main)
quadloop_add_module_tests(sim sim quadloop::sim_core quadloop_sim_test_main)
quadloop_add_module_tests(sim/scenario sim quadloop::sim_scenario quadloop_sim_test_main scenario)
quadloop_add_module_tests(sim/core sim quadloop::sim_core quadloop_sim_test_main core)
quadloop_add_module_tests(sim/sensors sim "quadloop::sim_sensors;quadloop::sim_core"
                          quadloop_sim_test_main sensors)
quadloop_add_module_tests(sim/loop sim quadloop::sim_loop quadloop_sim_test_main loop)
quadloop_add_module_tests(sim/render sim quadloop::sim_render quadloop_sim_test_main render)
quadloop_add_module_tests(sim/montecarlo sim quadloop::sim_montecarlo quadloop_sim_test_main
                          montecarlo)
