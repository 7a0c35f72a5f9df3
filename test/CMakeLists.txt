include(GoogleTest)

# quadloop_add_test(NAME SOURCES ... LIBS ... [LABELS ...]): one gtest binary, its tests discovered.
function(quadloop_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  # The benchmark maps the repository ships (worlds/maps/README.md).
  target_compile_definitions(${name} PRIVATE QUADLOOP_MAPS_DIR="${PROJECT_SOURCE_DIR}/worlds/maps")
  set(labels ${ARG_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS "${labels}"
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()

# Every test/<module>/<name>_test.cc becomes one binary linked with its module.
# Files named *_long_test.cc carry the label `long` (statistical runs, excluded from CI's fast set).
foreach(module planner controller sim)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cc)
  foreach(src ${tests})
    get_filename_component(stem ${src} NAME_WE)
    set(labels ${module})
    if(stem MATCHES "_long_test$")
      list(APPEND labels long)
    endif()
    set(libs quadloop::${module})
    if(module STREQUAL "sim")
      set(libs quadloop::app)
    endif()
    quadloop_add_test(${module}_${stem} SOURCES ${src} LIBS ${libs} LABELS ${labels})
    if(module STREQUAL "sim")
      # Tests of the command line run the real program.
      target_compile_definitions(${module}_${stem} PRIVATE QUADLOOP_BINARY="$<TARGET_FILE:quadloop>")
      add_dependencies(${module}_${stem} quadloop)
    endif()
  endforeach()
endforeach()
