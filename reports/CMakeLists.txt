add_library(lr_reports
  codequality_report.cc
  diff_report.cc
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

# The words and tables of `verify` and `simulate` (kinematic_tables.h): the typed rows of the
# verification and the simulation as text. A library of its own, so that `lightrocks` (lr_reports)
# does not link FCL and OMPL. The HTML report's rows are made from the same words, so everything
# that links the page links it.
add_library(lr_kinematic_report kinematic_tables.cc)
target_include_directories(lr_kinematic_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lr_kinematic_report PUBLIC lr_verification lr_sim)
target_link_libraries(lr_html_report PUBLIC lr_kinematic_report)
