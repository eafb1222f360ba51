# The kinematic simulation. It sees the workcell only through verification/kinematic_cell.h, so
# no Eigen, FCL or OMPL header is compiled here.
add_library(lr_sim
  evaluate.cc
  machine.cc
  program_cell.cc
  readings.cc
  scenario.cc
  simulate.cc
  simulated_robot.cc
  single_run.cc
  trace.cc
)
target_include_directories(lr_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lr_sim PUBLIC lr_analysis lr_verification PRIVATE nlohmann_json::nlohmann_json)
