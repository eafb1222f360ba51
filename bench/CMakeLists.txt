# Benchmarks are not tests: they print tables. Run bench/run_check_bench.sh after a build.
add_executable(lr_gen_library gen_library.cc)
add_executable(lr_bench_phases bench_phases.cc)
target_link_libraries(lr_bench_phases PRIVATE lr_analysis)
