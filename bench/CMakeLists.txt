# Benchmarks are not tests: they print tables. Run bench/run_check_bench.sh after a build.
add_executable(lr_gen_library gen_library.cc)
