add_library(lr_reports
  fingerprint.cc
  json_report.cc
  junit_report.cc
  location.cc
  sarif_report.cc
  statechart_report.cc
  text_report.cc
)
target_link_libraries(lr_reports PUBLIC lr_frontend lr_analysis PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(lr_reports PRIVATE LR_VERSION="${PROJECT_VERSION}")

# The HTML report (`lightrocks report`): diagrams laid out by Graphviz in-process.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GRAPHVIZ REQUIRED IMPORTED_TARGET libgvc libcgraph)
add_library(lr_html_report
  html/charts.cc
  html/execution_view.cc
  html/html_report.cc
  html/html_writer.cc
  html/net_diagram.cc
  html/page_assets.cc
)
target_include_directories(lr_html_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lr_html_report PRIVATE PkgConfig::GRAPHVIZ)
