# One library target per layer, each built from the folder of its name (src/<target>/); links
# point one way, "a <- b" meaning b links a:
#   core <- metrics <- scene <- sim <- io <- app (the vipro command); layout <- scene, physics;
#   physics <- navigation <- sim (navigation implements physics' Controller seam; physics knows no
#   controller but the direct one); files <- figure <- render <- app; files <- io
#   (render reads only the plain snapshot structs of include/vipro/render/snapshot.hpp)
# batches for src/ alone (a directory's variable): the tests and benchmarks compile file by file
if(VIPRO_UNITY_LIBRARIES)
  set(CMAKE_UNITY_BUILD ON)
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in
  ${PROJECT_BINARY_DIR}/generated/include/vipro/version.hpp @ONLY)

function(vipro_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(vipro_${name} STATIC ${L_SOURCES})
  add_library(vipro::${name} ALIAS vipro_${name})
  set_target_properties(vipro_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(vipro_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(vipro_${name} PUBLIC ${L_PUBLIC} PRIVATE vipro::options ${L_PRIVATE})
  target_compile_features(vipro_${name} PUBLIC cxx_std_20)
endfunction()

include(GNUInstallDirs)

# pure: no I/O, no Box2D, no GL
vipro_layer(core SOURCES core/graph.cpp core/large_pages.cpp core/connectivity.cpp core/gain.cpp core/counter.cpp core/history.cpp core/protocol.cpp core/second_order.cpp core/second_order_ring.cpp
  core/isa.cpp core/ring_kernel.cpp core/agent_gains.cpp core/link_network.cpp core/reference.cpp core/broadcasts.cpp core/consensus.cpp
  core/trigger_rules.cpp core/graph_order.cpp
  # the link exchanges behind LinkExchange: general, windowed (its dispatcher and lanes), disk
  core/exchange/general_exchange.cpp core/exchange/disk_exchange.cpp core/exchange/disk_link_limit.cpp core/exchange/windowed_exchange.cpp
  core/exchange/window_dispatch.cpp)
# The windowed exchange's loop per instruction set: one translation unit each, compiled with its own
# -m flags and picked at run time (src/core/exchange/window_dispatch.cpp); its results are
# bit-identical (tested). VIPRO_X86_ISAS also compiles in the ring kernels' AVX2/AVX-512 code and
# the processor check (src/core/isa.hpp: which flags each set needs, and why).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_sources(vipro_core PRIVATE core/exchange/window_avx2.cpp core/exchange/window_avx512.cpp)
  set_source_files_properties(core/exchange/window_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(core/exchange/window_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx512cd")
  target_compile_definitions(vipro_core PRIVATE VIPRO_X86_ISAS=1)
else()
  target_compile_definitions(vipro_core PRIVATE VIPRO_X86_ISAS=0)
endif()
# the spectral analysis (pure, like core): before scene, whose load warnings use it
vipro_layer(analysis SOURCES analysis/spectrum.cpp analysis/delay_system.cpp analysis/lifted_modes.cpp
  analysis/settling.cpp analysis/settling_modes.cpp analysis/settling_envelope.cpp analysis/aberth.cpp analysis/radius_tracker.cpp
  analysis/lifted_aberth.cpp analysis/arnoldi.cpp PUBLIC vipro::core PRIVATE Eigen3::Eigen)
if(VIPRO_FUZZ)
  # the fuzzers reach it only through the event-trigger warning's ρ; its Eigen templates, optimised
  # under clang's sanitizers, were most of the fuzz build (spectrum.cpp: 51 s of CPU at -O2, 28 s at -O0)
  target_compile_options(vipro_analysis PRIVATE -O0)
endif()
vipro_layer(metrics SOURCES metrics/metrics.cpp metrics/verdict.cpp)
vipro_layer(scene SOURCES scene/scene.cpp scene/key_places.cpp scene/reader.cpp scene/values.cpp scene/budget.cpp scene/link_bytes.cpp scene/read_network.cpp scene/read_schedule.cpp scene/edges_file.cpp scene/graphml_file.cpp scene/xml_scanner.cpp scene/read_protocol.cpp
  scene/read_sections.cpp scene/read_world.cpp scene/read_robot_tables.cpp scene/text_limits.cpp scene/map_image.cpp scene/trigger_warnings.cpp
  PUBLIC vipro::core vipro::metrics PRIVATE vipro::layout vipro::analysis tomlplusplus::tomlplusplus PkgConfig::stb)
# where the robots are: the state-to-target mapping, the arena, the obstacles, the layout checks
# (pure: no Box2D code; shape_limits.cpp reads Box2D's constants, to refuse what Box2D would assert
# on). Its headers are include/vipro/physics/ (namespace physics): the robots' model the scene reads.
# The navigator's plan grid (include/vipro/navigation/plan_grid.hpp, plan_regions.hpp) is built here
# too, pure as the rest: the load checks that each [[robot]] goal is reachable on the very grid the
# planner searches (layout/goal_paths.cpp), and scene links layout, not navigation.
vipro_layer(layout SOURCES layout/mapping.cpp layout/arena.cpp layout/layout.cpp layout/obstacles.cpp
  layout/shape_limits.cpp layout/free_starts.cpp layout/plan_grid.cpp layout/plan_regions.cpp layout/goal_paths.cpp
  layout/unknown_cells.cpp)
# the only layer that sees Box2D (privately: its headers show no Box2D type), and the Controller
# seam World calls, with the direct controller (controller.cpp)
vipro_layer(physics SOURCES physics/controller.cpp physics/world.cpp PUBLIC vipro::layout PRIVATE vipro::core box2d::box2d)
# the "navigate" controller: paths, ORCA, formation slots (pure: it includes no Box2D header)
vipro_layer(navigation SOURCES navigation/orca.cpp navigation/neighbour_grid.cpp
  navigation/assignment.cpp navigation/navigator.cpp navigation/braking_guard.cpp
  navigation/right_of_way.cpp navigation/turn_guard.cpp navigation/arrival.cpp PUBLIC vipro::physics)
vipro_layer(sim SOURCES sim/simulation.cpp sim/summary.cpp sim/robots.cpp sim/clearance.cpp sim/frames.cpp sim/series_recorder.cpp sim/radio.cpp
  sim/link_watch.cpp sim/reference_watch.cpp PUBLIC vipro::scene vipro::physics vipro::navigation)
# atomic output files, the output folder's transaction and its manifest: the base of io, shared
# with figure and render (headers include/vipro/io/files.hpp, manifest.hpp)
vipro_layer(files SOURCES files/files.cpp files/output_folder.cpp files/manifest.cpp)
# the end-of-run figures, laid out and drawn by cairo into PNG, SVG and PDF (no GL)
vipro_layer(figure SOURCES figure/draw.cpp figure/text.cpp figure/frame.cpp figure/content.cpp figure/run_figures.cpp figure/stability_map.cpp figure/sweep_figure.cpp figure/palette.cpp
  PRIVATE vipro::files PkgConfig::cairo Freetype::Freetype)
# the only layer that sees OpenGL (OSMesa), libpng, FreeType and stb; it reads plain snapshots only.
# OSMesa is not linked but loaded (dlopen) when the first frame is drawn (render/gl_library.hpp):
# its LLVM cost every process ~80 ms before main, frames or not; only its headers are used here.
vipro_layer(render SOURCES render/draw.cpp render/font.cpp render/gl_library.cpp render/gl_canvas.cpp render/encode.cpp
  render/ffmpeg_pipe.cpp render/compose.cpp render/plot.cpp PUBLIC vipro::figure
  PRIVATE vipro::files PkgConfig::stb Freetype::Freetype PNG::PNG Threads::Threads ${CMAKE_DL_LIBS})
target_include_directories(vipro_render PRIVATE ${osmesa_INCLUDE_DIRS})
vipro_layer(io SOURCES io/writers.cpp io/graphml_writer.cpp io/schema.cpp io/metrics_json.cpp io/metrics_network_rows.cpp PUBLIC vipro::sim vipro::files PRIVATE nlohmann_json::nlohmann_json)

# one run split over MPI ranks (docs/distributed.md): what it refuses and how it partitions the
# agents, from the model alone and built without MPI too (vipro analyze --ranks reports both);
# with MPI the halo exchange and the split run's loop
vipro_layer(distributed_refusal SOURCES distributed/refusal.cpp distributed/partition.cpp distributed/strips.cpp PUBLIC vipro::scene)
if(MPI_CXX_FOUND)
  vipro_layer(distributed SOURCES distributed/halo.cpp
    distributed/block_network.cpp distributed/band_law.cpp distributed/link_counts.cpp distributed/disk_run.cpp distributed/disk_watch.cpp distributed/ghost_share.cpp distributed/run.cpp
    PUBLIC vipro::io vipro::distributed_refusal PRIVATE MPI::MPI_CXX)
endif()

# the sweep's units (plan, models, ranks, pool, records, resume, summary), unit-tested on their own
add_library(vipro_sweep STATIC app/sweep/plan.cpp app/sweep/models.cpp app/sweep/ranks.cpp app/sweep/pool.cpp
  app/sweep/record.cpp app/sweep/run_one.cpp app/sweep/resume.cpp app/sweep/summary.cpp app/sweep/fingerprint.cpp)
target_include_directories(vipro_sweep PUBLIC ${PROJECT_SOURCE_DIR}/src/app)
target_link_libraries(vipro_sweep PUBLIC vipro::io PRIVATE vipro::options Threads::Threads)
target_include_directories(vipro_sweep PRIVATE ${PROJECT_BINARY_DIR}/generated/include)

# the subcommands, a library so that the Python package (src/python) runs scenes as `vipro run` does
add_library(vipro_app STATIC app/signals.cpp app/analyze_command.cpp app/analyze_refusal.cpp app/analyze_report.cpp app/analyze_format.cpp app/analyze_memory.cpp app/analyze_partition.cpp app/sweep_command.cpp app/run_command.cpp app/verdict_detail.cpp
  app/check_command.cpp app/describe.cpp app/render_output.cpp app/plot_command.cpp app/sweep_plot.cpp app/run_files.cpp app/csv_file.cpp)
set_target_properties(vipro_app vipro_sweep PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(vipro_app PUBLIC ${PROJECT_SOURCE_DIR}/src/app)
target_link_libraries(vipro_app PUBLIC vipro_sweep vipro::io vipro::render vipro::analysis vipro::distributed_refusal PRIVATE vipro::options
  CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
add_executable(vipro app/main.cpp)
target_link_libraries(vipro PRIVATE vipro_app vipro::options CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
if(MPI_CXX_FOUND)
  target_sources(vipro_app PRIVATE app/split_run.cpp)
  target_link_libraries(vipro_app PUBLIC vipro::distributed)
endif()
foreach(target vipro vipro_app vipro_sweep)
  if(MPI_CXX_FOUND)
    target_link_libraries(${target} PRIVATE MPI::MPI_CXX)
    target_compile_definitions(${target} PRIVATE VIPRO_HAVE_MPI=1)
  else()
    target_compile_definitions(${target} PRIVATE VIPRO_HAVE_MPI=0)
  endif()
endforeach()
# build/<preset>/vipro, the path the README uses
set_target_properties(vipro PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# the app preset's batches (CMAKE_UNITY_BUILD): the sources that compile alone
include(${PROJECT_SOURCE_DIR}/cmake/vipro_unity.cmake)
