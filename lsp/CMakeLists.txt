# The language server (`lightrocks lsp`): LSP 3.17 over stdio, served from the pipeline library.
# It lives in `lightrocks-verify`, so that hover, the simulation trace and "verify this process"
# reach the kinematic cell in-process.
add_library(lr_lsp
  json_rpc.cc
  text.cc
  workspace.cc
  context.cc
  server.cc
  diagnostics.cc
  navigation.cc
  index.cc
  pose_verdict.cc
  editing.cc
  completion.cc
  structure.cc
  views.cc
)
target_include_directories(lr_lsp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lr_lsp PUBLIC lr_pipeline_kinematic lr_reports lr_html_report
                      nlohmann_json::nlohmann_json Threads::Threads PRIVATE lr_frontend)
