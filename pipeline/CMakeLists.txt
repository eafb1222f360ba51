# The pipeline below the command line: options and (in-memory) sources in, one typed result
# out. `lr_pipeline` is the check (frontend and analysis); `lr_pipeline_kinematic` adds the
# workcell's verification and simulation, so that what only checks does not link OMPL and FCL.

# pugixml: the names of an SRDF's group states, taught poses for LR109 (srdf_poses.h).
find_package(pugixml REQUIRED)
find_package(Threads REQUIRED)
add_library(lr_pipeline analyze.cc check.cc config.cc recheck.cc srdf_poses.cc)
target_include_directories(lr_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lr_pipeline PUBLIC lr_analysis lr_frontend
                      PRIVATE tomlplusplus::tomlplusplus pugixml::pugixml)

# report_*.cc: what `report` gathers from the phases' results into the page's data.
add_library(lr_pipeline_kinematic kinematic.cc report_gather.cc report_findings.cc
            report_replay.cc)
target_link_libraries(lr_pipeline_kinematic PUBLIC lr_pipeline lr_verification lr_sim lr_html_report
                      lr_reports)
target_compile_definitions(lr_pipeline_kinematic PRIVATE LR_VERSION="${PROJECT_VERSION}")

# `diff`: two versions (folders or git revisions, git_tree.cc) checked and compared; the C++
# target tells which models' generated code changed. diff_kinematic.cc adds the poses and motions
# of a workcell: each version verified (diff_verify.cc), HEAD's roots that the change does not
# reach taken from BASE when the workcell and its files are the same (diff_cell.cc).
add_library(lr_pipeline_diff diff.cc diff_semantic.cc git_tree.cc)
target_link_libraries(lr_pipeline_diff PUBLIC lr_pipeline lr_codegen lr_reports)
add_library(lr_pipeline_diff_kinematic diff_kinematic.cc diff_verify.cc diff_cell.cc)
target_link_libraries(lr_pipeline_diff_kinematic PUBLIC lr_pipeline_diff lr_pipeline_kinematic)
