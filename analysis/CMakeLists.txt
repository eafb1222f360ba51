add_library(lr_analysis
  constant.cc
  internal/closest_name.cc
  internal/expr_checker.cc
  markov_chain.cc
  outcome_stats.cc
  probability.cc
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

# SuiteSparse's KLU for the sparse LU of the probabilistic analysis (Debian libsuitesparse-dev).
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(KLU_LIBRARY klu REQUIRED)
target_include_directories(lr_analysis PRIVATE ${KLU_INCLUDE_DIR})
target_link_libraries(lr_analysis PRIVATE ${KLU_LIBRARY})

# The components of a large chain are factorised on several threads (markov_chain.cc).
find_package(Threads REQUIRED)
target_link_libraries(lr_analysis PRIVATE Threads::Threads)
