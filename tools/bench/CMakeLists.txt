# Speed targets are checked here, not by timed tests. Run: build/release/tools/bench/vipro_bench
find_package(benchmark REQUIRED)
add_executable(vipro_bench bench_core.cpp)
target_link_libraries(vipro_bench PRIVATE vipro::io vipro::options benchmark::benchmark)
