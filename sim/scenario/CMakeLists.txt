# Scenario and sweep config structs of every sim role, the one strict YAML reader, user errors.
quadloop_sim_library(scenario
  SOURCES config.cc sweep_config.cc
  LIBS quadloop::planner quadloop::controller Eigen3::Eigen nlohmann_json::nlohmann_json)
target_link_libraries(quadloop_sim_scenario PRIVATE yaml-cpp)
# Data files (config/, models/, worlds/) are found relative to the source tree.
target_compile_definitions(quadloop_sim_scenario PUBLIC QUADLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
