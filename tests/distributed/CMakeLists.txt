# One run split over MPI ranks (src/distributed, docs/distributed.md), under the `mpi` label:
# byte-identical outputs against the single process, and the refusals. Tiny scenes: each test
# runs the scene once alone and once per rank count.
set(split_work ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${split_work})

# the partition and the band kernel, pure (no MPI), and the split run's check of its second load
add_executable(test_distributed test_partition.cpp test_strips.cpp test_band.cpp test_split_fingerprint.cpp)
target_link_libraries(test_distributed PRIVATE vipro_test_main vipro::distributed vipro_app vipro::options)
catch_discover_tests(test_distributed TEST_PREFIX "test_distributed: " PROPERTIES LABELS mpi)

if(NOT MPIEXEC_EXECUTABLE)
  return()
endif()
# PARTITION: the order metrics.json's distributed member must say the blocks were cut along
function(vipro_split name)
  cmake_parse_arguments(S "" "PARTITION" "ARGS" ${ARGN})
  list(JOIN S_ARGS "|" joined)
  string(MAKE_C_IDENTIFIER "${name}" dir)
  if(NOT S_PARTITION)
    set(S_PARTITION index)
  endif()
  add_test(NAME "mpi: ${name} over 2 and 4 ranks is the single process, byte for byte"
    COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> -DMPIEXEC=${MPIEXEC_EXECUTABLE} "-DARGS=${joined}"
      -DPARTITION=${S_PARTITION}
      "-DRANKS=2|4" -DWORK=${split_work}/${dir} -P ${CMAKE_CURRENT_SOURCE_DIR}/split_run.cmake)
  # OpenMPI leaks from plugins it has unloaded by exit (as the MPI sweep's test)
  set_tests_properties("mpi: ${name} over 2 and 4 ranks is the single process, byte for byte" PROPERTIES
    LABELS mpi ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endfunction()
# the paper's ring (adaptive gain: δ reduced every step), d = 7: a halo of 7 rows per exchange
vipro_split("a ring of 300, d = 7" ARGS --set physics.enabled=false --set network.agents=300 --set network.delay=7 --set steps=120)
# a path: its first and last blocks' end agents hear one neighbour (the band kernel's ends), 2-D
vipro_split("a path of 301, 2-D, d = 5" ARGS --set physics.enabled=false --set network.topology=\"path\" --set network.agents=301
  --set network.dimensions=2 --set network.delay=5 --set steps=80 --set output.every=3)
# d = 0: an exchange every step; the full law
vipro_split("a ring of 200, d = 0, the full law" ARGS --set physics.enabled=false --set network.agents=200 --set network.delay=0
  --set network.model=\"full\" --set steps=60 --set output.every=7)
# a 2-D grid split into bands of rows, sums of up to four terms, d above the batch limit
vipro_split("a 2-D grid of 18 x 16, d = 70" ARGS --set physics.enabled=false --set network.topology=\"grid\" --set network.agents=288
  --set network.rows=18 --set network.cols=16 --set network.dimensions=2 --set network.delay=70 --set steps=200
  --set output.every=10)
# a weighted custom graph: blocks hear several blocks
vipro_split("a weighted custom graph of 150" ARGS ${CMAKE_CURRENT_SOURCE_DIR}/chords.toml)

# per-link delays 0 .. 9 and Bernoulli loss: the draws keyed by the whole graph's links, a halo
# every step (over 4 ranks some cross-rank link has delay 0: its row moves the step it is made),
# and the per-link figures of metrics.json (600 links)
vipro_split("a ring of 300, per-link delays 0..9, loss 0.2" ARGS --set physics.enabled=false --set network.agents=300
  --set network.delay_min=0 --set network.delay_max=9 --set network.loss=0.2 --set steps=120)
# per-link delays 3 .. 70 and the Gilbert–Elliott chain on a 2-D grid: a halo every 3 steps, the
# general exchange (the chain beyond delay 63; the other tests run the windowed one), more than
# the 1000 links metrics.json lists one by one
vipro_split("a 2-D grid of 18 x 16, per-link delays 3..70, Gilbert-Elliott loss" ARGS --set physics.enabled=false
  --set network.topology=\"grid\" --set network.agents=288 --set network.rows=18 --set network.cols=16
  --set network.dimensions=2 --set network.delay_min=3 --set network.delay_max=70 --set network.loss_model=\"gilbert-elliott\"
  --set steps=150 --set output.every=10)
# a directed custom graph, a delay per link from its file (0 .. 8), Gilbert–Elliott loss
vipro_split("a directed custom graph of 60, delays per link from its file" ARGS ${CMAKE_CURRENT_SOURCE_DIR}/links.toml)
# a run that diverges (step 600) on per-link delays: a block whose own row is still finite sends
# none of that row's messages, as the single process does not (a tester found the ranks above 0
# counting one step more in metrics.json's network part)
vipro_split("a ring of 40, per-link delays 2..6, diverging" ARGS --set physics.enabled=false --set network.agents=40
  --set network.delay_min=2 --set network.delay_max=6 --set gain.mode=\"constant\" --set gain.value=2.0 --set steps=700
  --set expect.verdict=\"diverged\")

# network.partition = "rcm": a grid of 15 x 20 numbered at random (shuffled_grid.toml), its blocks
# cut along the reverse Cuthill–McKee order (not runs of the index: states.csv and the final means
# put back in index order on rank 0); the uniform delay; a delay per link from
# shuffled_grid_delays.csv (0 .. 70: cross-rank links of delay 0, a halo every step) with Bernoulli
# loss (the windowed exchange, a key run per row) and with the Gilbert–Elliott chain (beyond delay
# 63: the general exchange's key runs); the directed
# graph of links.toml, its agents numbered at random (links_shuffled.csv: index order's halo is
# RCM's twice; the order of its undirected graph, its 100 links listed one by one)
vipro_split("a shuffled grid of 15 x 20, partition rcm, d = 6" PARTITION rcm ARGS ${CMAKE_CURRENT_SOURCE_DIR}/shuffled_grid.toml
  --set network.delay=6)
vipro_split("a shuffled grid of 15 x 20, partition rcm, per-link delays 0..70, loss 0.2" PARTITION rcm
  ARGS ${CMAKE_CURRENT_SOURCE_DIR}/shuffled_grid.toml --set network.edges_file=\"shuffled_grid_delays.csv\"
  --set network.loss=0.2 --set output.every=5)
vipro_split("a shuffled grid of 15 x 20, partition rcm, per-link delays 0..70, Gilbert-Elliott loss" PARTITION rcm
  ARGS ${CMAKE_CURRENT_SOURCE_DIR}/shuffled_grid.toml --set network.edges_file=\"shuffled_grid_delays.csv\"
  --set network.loss_model=\"gilbert-elliott\" --set network.dimensions=2 --set output.every=10)
vipro_split("a directed custom graph of 60, partition rcm, delays per link from its file" PARTITION rcm
  ARGS ${CMAKE_CURRENT_SOURCE_DIR}/links.toml --set network.partition=\"rcm\"
  --set network.edges_file=\"links_shuffled.csv\")
# RCM where it is not narrower: a star whose hub is agent 63 keeps index order, and says why
vipro_split("a star of 200 whose hub is agent 63, partition rcm" PARTITION "index (rcm not narrower)"
  ARGS ${CMAKE_CURRENT_SOURCE_DIR}/star.toml)

# topology "disk": strips of where the agents start, each rank's radio over its own agents and
# the ghosts its owners send each step, its pairs cut to its receivers, the connectivity measured
# on rank 0 from the links it gathers (disk_run.hpp, ghost_share.hpp). A moving swarm at
# d = 2 with loss (pairs entering and leaving range, λ₂ every 4 steps); at d = 0 with the full law,
# heavier loss, log-distance path loss with shadowing drawn per pair (the radio blocks messages),
# connectivity every 3 steps and disconnected at times; jitter; a static grid formation at d = 3
vipro_split("a moving disk of 240, d = 2, loss 0.15" PARTITION strips ARGS ${CMAKE_CURRENT_SOURCE_DIR}/disk.toml)
vipro_split("a moving disk of 240, d = 0, the full law, path loss and shadowing" PARTITION strips ARGS ${CMAKE_CURRENT_SOURCE_DIR}/disk.toml
  --set network.delay=0 --set network.loss=0.3 --set network.connectivity_every=3 --set network.model=\"full\"
  --set network.radio.sensitivity_dbm=-40.0 --set network.radio.shadowing_db=4.0 --set steps=80)
# jitter on a disk: each receiver's messages wait in the lists of their arrival steps, fifo
vipro_split("a moving disk of 240, jitter up to 4 steps, fifo, d = 1" PARTITION strips ARGS ${CMAKE_CURRENT_SOURCE_DIR}/disk.toml
  --set network.delay=1 --set network.jitter=\"uniform\" --set network.jitter_max=4 --set network.delivery=\"fifo\" --set steps=100)
vipro_split("a static disk (a grid formation), d = 3" PARTITION strips ARGS ${CMAKE_CURRENT_SOURCE_DIR}/disk.toml
  --set robots.formation=\"grid\" --set robots.scale=1e-6 --set network.radio.range=0.5 --set network.delay=3
  --set network.loss=0.1)

# a disk's link limit passed by one rank's receivers at step 1: every rank stops, none hangs
add_test(NAME "mpi: a disk's link limit on one rank stops every rank, the earlier outputs as they were"
  COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
    -DSCENE=${CMAKE_CURRENT_SOURCE_DIR}/disk.toml -DWORK=${split_work}/link-limit -P ${CMAKE_CURRENT_SOURCE_DIR}/split_link_limit.cmake)
set_tests_properties("mpi: a disk's link limit on one rank stops every rank, the earlier outputs as they were" PROPERTIES
  LABELS mpi ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")

# refused under R > 1: exit 2, a message that says what is not distributed, nothing written
function(vipro_split_refused name regex)
  cmake_parse_arguments(S "" "" "ARGS" ${ARGN})
  string(MAKE_C_IDENTIFIER "${name}" dir)
  list(JOIN S_ARGS "|" joined)
  add_test(NAME "mpi: refused over 2 ranks: ${name}"
    COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> -DMPIEXEC=${MPIEXEC_EXECUTABLE} "-DARGS=${joined}"
      "-DREGEX=${regex}" -DWORK=${split_work}/refused-${dir} -P ${CMAKE_CURRENT_SOURCE_DIR}/split_refused.cmake)
  set_tests_properties("mpi: refused over 2 ranks: ${name}" PROPERTIES
    LABELS mpi ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endfunction()
vipro_split_refused("Box2D robots" "the split run does not distribute Box2D robots \\(physics.enabled\\)"
  ARGS --no-render --set physics.enabled=true --set steps=5)
vipro_split_refused("frames" "frames and video \\(render.enabled; --no-render turns them off\\)"
  ARGS --set physics.enabled=false --set render.enabled=true --set steps=10)
# of the per-link network: jitter, link timeouts and the message trace (fixed delays and loss run)
vipro_split_refused("jitter, link timeouts, the message trace"
  "jitter \\(network.jitter\\); link timeouts \\(network.link_timeout\\); the message trace \\(output.messages\\)"
  ARGS --no-render --set physics.enabled=false --set network.jitter=\"uniform\" --set network.link_timeout=5
  --set output.messages=true --set steps=10)
# the radio on a fixed graph (its carry() needs every sender's row of this step)
vipro_split_refused("the radio on a fixed graph" "the radio on a fixed graph \\(network.radio without topology disk\\)"
  ARGS --no-render --set physics.enabled=false --set network.radio.range=2.0 --set steps=10)
vipro_split_refused("per-agent gains and a leader" "a leader \\(protocol.leader\\); per-agent gains \\(gain.mode local or age\\)"
  ARGS --no-render --set physics.enabled=false --set gain.mode=\"local\" --set protocol.leader=0 --set steps=10)

# the memory budget per rank: runs once split, refused with the number of ranks it needs
add_test(NAME "mpi: the memory budget holds per rank, and a refusal says how many ranks a run needs"
  COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DWORK=${split_work}/budget
    -P ${CMAKE_CURRENT_SOURCE_DIR}/split_budget.cmake)
set_tests_properties("mpi: the memory budget holds per rank, and a refusal says how many ranks a run needs" PROPERTIES
  LABELS mpi ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")

# SIGINT to a rank (mpirun exits 130) and to mpirun itself (exit 1, OpenMPI's): the earlier outputs
# as they were, no staging folder left
foreach(case rank mpirun)
  add_test(NAME "mpi: interrupt: SIGINT to ${case} leaves the earlier outputs as they were"
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/split_interrupt.sh $<TARGET_FILE:vipro> ${MPIEXEC_EXECUTABLE} ${split_work} ${case})
  set_tests_properties("mpi: interrupt: SIGINT to ${case} leaves the earlier outputs as they were" PROPERTIES
    LABELS "mpi;interrupt" ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endforeach()

# a stop flag on a rank other than 0 after the last row, while rank 0 writes: every rank stops,
# exit 130, the earlier outputs as they were (a test-only hook raises it: the moment cannot be timed)
add_test(NAME "mpi: interrupt: a stop on rank 1 of 2 or 2 of 3 after the last step leaves the earlier outputs as they were"
  COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> -DMPIEXEC=${MPIEXEC_EXECUTABLE} "-DRANKS=1 of 2|2 of 3"
    -DWORK=${split_work}/stop-after-run -P ${CMAKE_CURRENT_SOURCE_DIR}/split_stop_after_run.cmake)
set_tests_properties("mpi: interrupt: a stop on rank 1 of 2 or 2 of 3 after the last step leaves the earlier outputs as they were"
  PROPERTIES LABELS "mpi;interrupt" ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")

# ranks that loaded different scenes (mpirun A : B): exit 2 on every rank, one message, nothing written
add_test(NAME "mpi: refused: ranks that loaded different scenes"
  COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DWORK=${split_work}/mismatch
    -P ${CMAKE_CURRENT_SOURCE_DIR}/split_mismatch.cmake)
set_tests_properties("mpi: refused: ranks that loaded different scenes" PROPERTIES
  LABELS mpi ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
