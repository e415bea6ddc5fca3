# Speed targets are checked here, not by timed tests. Run: build/release/tools/bench/vipro_bench
find_package(benchmark REQUIRED)
add_executable(vipro_bench bench_core.cpp)
target_link_libraries(vipro_bench PRIVATE vipro::io vipro::analysis vipro::options benchmark::benchmark Threads::Threads)

# physics: compares with a bare Box2D world, so it links Box2D itself
add_executable(vipro_bench_physics bench_physics.cpp)
target_link_libraries(vipro_bench_physics PRIVATE vipro::sim vipro::options benchmark::benchmark box2d::box2d)
target_compile_definitions(vipro_bench_physics PRIVATE VIPRO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(vipro_bench_render bench_render.cpp)
target_link_libraries(vipro_bench_render PRIVATE vipro::render vipro::sim vipro::options benchmark::benchmark)

# whole runs as a process against a plain loop (the start-up target of the architecture issue)
# and the moving disk swarm against its plain C peer (swarm_peer.c), start-up at 10^6
# (the peer is plain C, built as any C program is: -O3, not through vipro's C++ options)
enable_language(C)
add_library(vipro_swarm_peer STATIC swarm_peer.c)
target_compile_options(vipro_swarm_peer PRIVATE -O3 -Wall -Wextra)
add_executable(vipro_bench_run bench_whole_run.cpp bench_swarm.cpp)
target_link_libraries(vipro_bench_run PRIVATE vipro::sim vipro::options vipro_swarm_peer benchmark::benchmark m)
target_compile_definitions(vipro_bench_run PRIVATE VIPRO_BINARY="$<TARGET_FILE:vipro>" VIPRO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(vipro_bench_run vipro)

# the analysis: ρ per gain, dense against the Aberth continuation (the stability map's cost)
add_executable(vipro_bench_analysis bench_analysis.cpp)
target_link_libraries(vipro_bench_analysis PRIVATE vipro::analysis vipro::scene vipro::options benchmark::benchmark)
target_compile_definitions(vipro_bench_analysis PRIVATE VIPRO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# one rank's step of a split run: the band kernel against the CSR kernel (src/distributed)
if(TARGET vipro_distributed)
  add_executable(vipro_bench_split bench_split.cpp)
  target_link_libraries(vipro_bench_split PRIVATE vipro::distributed vipro::options benchmark::benchmark)
endif()

# the planner on its largest grid: a plan from and to blocked cells, the nearest-free-cell lookup
add_executable(vipro_bench_plan bench_plan.cpp)
target_link_libraries(vipro_bench_plan PRIVATE vipro::layout vipro::options benchmark::benchmark)
