find_package(Catch2 2 REQUIRED)
include(Catch)

# one Catch2 main, compiled once
add_library(vipro_test_main OBJECT test_main.cpp)
target_link_libraries(vipro_test_main PUBLIC Catch2::Catch2)

# tests mirror the source tree: tests/<module>/ for src/<module>/
function(vipro_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  # catch_discover_tests passes each name through a CMake list: a ';' in a TEST_CASE name splits it,
  # and CTest then runs a filter that matches nothing and reports it passed
  foreach(source ${T_SOURCES})
    file(STRINGS ${source} semicolon_names REGEX "TEST_CASE\\(\"[^\"]*;")
    if(semicolon_names)
      message(FATAL_ERROR "tests/${source}: a TEST_CASE name holds ';', which CTest cannot run: ${semicolon_names}")
    endif()
  endforeach()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE vipro_test_main ${T_LIBS} vipro::options)
  target_compile_definitions(${name} PRIVATE VIPRO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES LABELS unit)
endfunction()

vipro_test(test_core SOURCES core/test_rng.cpp core/test_graph.cpp core/test_consensus.cpp
  core/test_oracle.cpp core/test_kernels.cpp core/test_network.cpp core/test_link_key.cpp core/test_exchange.cpp core/test_isa.cpp core/test_connectivity.cpp core/test_disk_rows.cpp core/test_protocol_def.cpp core/test_own_term.cpp core/test_second_order.cpp core/test_plain_step.cpp core/test_overwrite_buffer.cpp
  core/test_graph_order.cpp
  LIBS vipro::core Eigen3::Eigen)
vipro_test(test_bench SOURCES bench/test_private_dir.cpp)  # tools/bench
vipro_test(test_metrics SOURCES metrics/test_metrics.cpp metrics/test_verdict.cpp metrics/test_unchecked.cpp LIBS vipro::metrics)
vipro_test(test_scene SOURCES scene/test_scene.cpp scene/test_free_starts.cpp scene/test_keys.cpp scene/test_robot_tables.cpp scene/test_goal_reach.cpp scene/test_trigger_scene.cpp scene/test_printable.cpp scene/test_graphml.cpp scene/test_edges_stop.cpp scene/test_edges_budget.cpp scene/test_memory_estimate.cpp scene/test_link_bytes.cpp scene/test_values_fingerprint.cpp LIBS vipro::scene)
vipro_test(test_fuzz_replay SOURCES fuzz/test_replay.cpp fuzz/fuzz_scene.cpp LIBS vipro::scene)
vipro_test(test_analysis SOURCES analysis/test_spectrum.cpp analysis/test_prediction.cpp analysis/test_tracker_check.cpp analysis/test_stop.cpp analysis/test_modes_path.cpp analysis/test_slow_settling.cpp LIBS vipro::analysis vipro::sim Eigen3::Eigen)
vipro_test(test_navigation SOURCES navigation/test_orca.cpp navigation/test_planning.cpp navigation/test_plan_regions.cpp navigation/test_nearest_free.cpp navigation/test_coarse_cells.cpp navigation/test_braking_guard.cpp
  navigation/test_right_of_way.cpp navigation/test_turn_guard.cpp navigation/test_arrival.cpp LIBS vipro::navigation)
vipro_test(test_physics SOURCES physics/test_physics.cpp physics/test_obstacles.cpp physics/test_navigate.cpp LIBS vipro::physics vipro::navigation)
vipro_test(test_render SOURCES render/test_render.cpp LIBS vipro::render vipro::sim)
vipro_test(test_figure SOURCES figure/test_figures.cpp LIBS vipro::figure vipro::render)
vipro_test(test_sim SOURCES sim/test_determinism.cpp sim/test_run_outputs.cpp sim/test_robots.cpp sim/test_verdicts.cpp sim/test_frames.cpp sim/test_live_metrics.cpp sim/test_radio.cpp sim/test_radio_receivers.cpp sim/test_disk_gains.cpp sim/test_custom_law.cpp sim/test_run_end.cpp sim/test_robot_goals.cpp sim/test_graph_rerun.cpp sim/test_metrics_settings.cpp LIBS vipro::io)
vipro_test(test_app SOURCES app/test_sweep.cpp app/test_pool.cpp app/test_signals.cpp LIBS vipro_sweep vipro_app)
# the loader's bounds on hostile input (docs/limits.md)
vipro_test(test_limits SOURCES scene/test_limits.cpp LIBS vipro::scene vipro::layout)
# the map fuzz target's seeds, replayed beside the scene's (its own LLVMFuzzerTestOneInput left out)
target_sources(test_fuzz_replay PRIVATE fuzz/fuzz_map.cpp)
target_link_libraries(test_fuzz_replay PRIVATE vipro::layout)
target_compile_definitions(test_fuzz_replay PRIVATE VIPRO_FUZZ_REPLAY=1)
vipro_test(test_io SOURCES io/test_manifest.cpp io/test_atomic_file.cpp io/test_output_reference.cpp LIBS vipro::files vipro_sweep
  nlohmann_json::nlohmann_json)

# after every catch_discover_tests above: it labels the slow Catch2 cases. CTest would ignore a
# name that matches no test, so each must be a TEST_CASE of its binary's sources.
file(STRINGS slow_unit_tests.txt slow_unit_tests REGEX "^[^#]" ENCODING UTF-8)
foreach(slow_test IN LISTS slow_unit_tests)
  string(FIND "${slow_test}" ":" colon)  # binary:case
  string(SUBSTRING "${slow_test}" 0 ${colon} slow_binary)
  math(EXPR colon "${colon} + 1")
  string(SUBSTRING "${slow_test}" ${colon} -1 slow_case)
  get_target_property(slow_sources ${slow_binary} SOURCES)
  set(slow_found FALSE)
  foreach(source IN LISTS slow_sources)
    file(READ ${source} text)
    string(FIND "${text}" "TEST_CASE(\"${slow_case}\"" at)
    if(at GREATER -1)
      set(slow_found TRUE)
    endif()
  endforeach()
  if(NOT slow_found)
    message(FATAL_ERROR "tests/slow_unit_tests.txt: '${slow_test}' is no TEST_CASE of ${slow_binary}")
  endif()
endforeach()
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/slow_unit_tests.cmake)

add_subdirectory(cli)
if(TARGET vipro_distributed)
  add_subdirectory(distributed)
endif()
add_subdirectory(regression)
add_subdirectory(package)
if(VIPRO_PYTHON)
  add_subdirectory(python)
  add_subdirectory(validation)
endif()

# the per-ISA translation units keep everything but their entry points internal
add_test(NAME "core: the AVX2 and AVX-512 units export only their entry points"
  COMMAND ${CMAKE_COMMAND} "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:vipro_core>,|>" -DNM=${CMAKE_NM}
    "-DX86_ISAS=$<IN_LIST:VIPRO_X86_ISAS=1,$<TARGET_PROPERTY:vipro_core,COMPILE_DEFINITIONS>>"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/core/isa_symbols.cmake)
set_tests_properties("core: the AVX2 and AVX-512 units export only their entry points" PROPERTIES LABELS unit)

# Every test carries the label of its kind, so that `ctest -L cli` (or -LE slow) picks a part of
# the suite: unit (Catch2), cli, regression, python, validation (each folder sets its own with
# the LABELS directory property); slow marks the tests that take more than about ten seconds on a
# 2-core machine, which the `fast` test preset leaves out.
