# Benchmarks are not tests: they print tables. Run bench/run_check_bench.sh after a build.
add_executable(lr_gen_library gen_library.cc)
add_executable(lr_bench_phases bench_phases.cc)
target_link_libraries(lr_bench_phases PRIVATE lr_analysis)

# Verification benchmarks compare with KDL (Debian liborocos-kdl-dev) when it is installed.
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  add_executable(lr_bench_verification bench_verification.cc)
  target_include_directories(lr_bench_verification PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(lr_bench_verification PRIVATE lr_verification Eigen3::Eigen ${orocos_kdl_LIBRARIES})
  # IK on the iiwa, the shared Panda and the UR5-like arms, closed form and numerical, beside KDL.
  add_executable(lr_bench_ik bench_ik.cc)
  target_include_directories(lr_bench_ik PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(lr_bench_ik PRIVATE lr_verification Eigen3::Eigen ${orocos_kdl_LIBRARIES})
endif()

# Exhaustive verification of the shipped case studies (issue 5's 2 s goal).
add_executable(lr_bench_simulation bench_simulation.cc)
target_link_libraries(lr_bench_simulation PRIVATE lr_driver lr_sim lr_verification)

# The probabilistic analysis at scale, with a dense Eigen LU beside KLU (issue 6).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_executable(lr_bench_probability bench_probability.cc)
target_link_libraries(lr_bench_probability PRIVATE lr_driver lr_analysis Eigen3::Eigen)

# Every code generation target over one checked library (issue 7's 3 s goal).
add_executable(lr_bench_codegen bench_codegen.cc)
target_link_libraries(lr_bench_codegen PRIVATE lr_driver lr_codegen)

# `lightrocks verify` and collision checks on the published robots in ../shared/robots.
add_executable(lr_bench_real_robots bench_real_robots.cc)
target_link_libraries(lr_bench_real_robots PRIVATE lr_verify_driver lr_verification Eigen3::Eigen
                      nlohmann_json::nlohmann_json)

# The language server on a synthetic library (issue 15's editing-loop goals).
add_executable(lr_bench_lsp bench_lsp.cc)
target_link_libraries(lr_bench_lsp PRIVATE nlohmann_json::nlohmann_json)

# The editor's re-check in process (Recheck), without the language server around it.
add_executable(lr_bench_recheck bench_recheck.cc)
target_link_libraries(lr_bench_recheck PRIVATE lr_pipeline)
