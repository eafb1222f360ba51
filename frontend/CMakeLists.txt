add_library(lr_frontend
  ast.cc
  ast_dump.cc
  diagnostic.cc
  lexer.cc
  loader.cc
  overlays.cc
  parse_action.cc
  parse_class_diagram.cc
  parse_expression.cc
  parse_net.cc
  parse_workcell.cc
  parser.cc
  printer.cc
  source.cc
  symbol_table.cc
  token.cc
  units.cc
)
target_include_directories(lr_frontend PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(lr_frontend PUBLIC Threads::Threads)
