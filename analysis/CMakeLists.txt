add_library(lr_analysis
  internal/expr_checker.cc
  net_analysis.cc
  program.cc
  resolve.cc
  resolve_action.cc
  resolve_class_diagram.cc
  resolve_net.cc
  resolve_workcell.cc
  scope.cc
  statechart.cc
  types.cc
)
target_link_libraries(lr_analysis PUBLIC lr_frontend)
