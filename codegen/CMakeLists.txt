# Generators from the statechart IR (docs/codegen.md): one target per file, listed in
# generators.cc.
add_library(lr_codegen
  cpp_target.cc
  dot_target.cc
  expression_writer.cc
  generators.cc
  java_target.cc
  literals.cc
  names.cc
  net_plan.cc
  promela_target.cc
  scxml_target.cc
)
target_include_directories(lr_codegen PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lr_codegen PUBLIC lr_analysis)

# `generate --target all` runs the targets on several threads (generators.cc).
find_package(Threads REQUIRED)
target_link_libraries(lr_codegen PRIVATE Threads::Threads)
