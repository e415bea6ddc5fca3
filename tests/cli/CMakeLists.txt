# Command-line tests: exit codes, messages with positions, nothing written on bad input.
set_property(DIRECTORY PROPERTY LABELS cli)  # ctest -L cli
set(cli_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(bad ${CMAKE_CURRENT_SOURCE_DIR}/bad)
set(good ${CMAKE_CURRENT_SOURCE_DIR}/good)

function(vipro_cli name)
  cmake_parse_arguments(C "" "EXIT;STDERR;STDOUT;ABSENT;KEEP;EXPECT_FILES;CLEAN" "ARGS" ${ARGN})
  list(JOIN C_ARGS "|" joined)
  set(defs -DVIPRO=$<TARGET_FILE:vipro> "-DARGS=${joined}" -DEXIT=${C_EXIT} -DWORKDIR=${cli_work})
  foreach(opt STDERR STDOUT ABSENT KEEP EXPECT_FILES CLEAN)
    if(DEFINED C_${opt})
      list(APPEND defs "-D${opt}=${C_${opt}}")
    endif()
  endforeach()
  add_test(NAME "cli: ${name}" COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_case.cmake)
endfunction()
file(MAKE_DIRECTORY ${cli_work})

# --- bad input: exit 2, file:line:column, nothing written ----------------------------------------
function(vipro_bad_scene file regex)
  vipro_cli("bad scene ${file}" ARGS run ${bad}/${file}.toml --out ${cli_work}/bad-${file}
    EXIT 2 STDERR "${regex}" ABSENT ${cli_work}/bad-${file})
endfunction()
vipro_bad_scene(unknown-key "unknown-key.toml:2:1: unknown key 'network.dealy' \\(did you mean 'delay'\\?\\)")
vipro_bad_scene(wrong-type "wrong-type.toml:1:9: steps: expected an integer, found a string")
vipro_bad_scene(few-agents "few-agents.toml:2:10: network.agents: expected an integer in 2\\.\\.")
vipro_bad_scene(negative-delay "negative-delay.toml:2:9: network.delay: expected an integer in 0\\.\\.")
vipro_bad_scene(zero-gain "zero-gain.toml:3:9: gain.value: expected a number in \\(0, ")
vipro_bad_scene(robot-starts-overlap "robot-starts-overlap.toml:7:9: robot 1 starts at \\(0\\.1, 0\\.1\\) m, 0\\.1414 m from robot 0's start")
vipro_bad_scene(robot-goal-in-obstacle "robot-goal-in-obstacle.toml:10:22: robot 0's goal 1 \\(1\\.1, 0\\) m is 0 m from obstacle 0")
vipro_bad_scene(robot-start-against-wall "robot-start-against-wall.toml:10:9: robot 0.s start \\(-1\\.86, 0\\) m is outside, across or against the walls of the arena")
vipro_bad_scene(min-above-max "min-above-max.toml:3:7: gain: min must not exceed max")
vipro_bad_scene(low-above-high "low-above-high.toml:2:7: initial: low must be below high")
vipro_bad_scene(values-length "values-length.toml:5:10: initial.values: expected 6 entries \\(network.agents\\), found 3")
vipro_bad_scene(disconnected "disconnected.toml:3:9: network: the graph is not connected")
vipro_bad_scene(nan "nan.toml:2:7: initial.low: expected a finite number, found nan")
vipro_bad_scene(inf "inf.toml:2:7: gain.max: expected a finite number, found inf")
vipro_bad_scene(steps-limit "steps-limit.toml:1:9: steps: expected an integer in 1\\.\\.1000000000")
vipro_bad_scene(syntax "syntax.toml:2:9: not valid TOML")
# network.edges_file: errors at the CSV's line and column (a missing file at the scene's key)
vipro_bad_scene(edges-file-value "edges-file-value.csv:3:3: network.edges_file: to: expected an integer in 0\\.\\.99999999, found 'x'")
vipro_bad_scene(edges-file-header "edges-file-header.csv:1:1: network.edges_file: the first line must be the header from,to")
# a control byte in the file is quoted as \x1b, never sent raw to the terminal (no [ in a regex here:
# an unmatched bracket keeps a CMake list from splitting)
vipro_bad_scene(edges-file-control "edges-file-control.csv:2:3: network.edges_file: to: expected an integer in 0\\.\\.99999999, found '1\\\\x1b.31mRED'")
vipro_bad_scene(edges-file-asymmetric "edges-file-asymmetric.csv:4:1: network.edges_file: the link 1 -> 2 has no reverse of the same weight")
vipro_bad_scene(edges-file-columns "edges-file-columns.csv:3:4: network.edges_file: expected 3 values, found 2")
# a spreadsheet's byte-order mark is no part of the header (the error is past it); a line of many
# commas is refused without splitting it all
vipro_bad_scene(edges-file-bom "edges-file-bom.csv:2:1: network.edges_file: the link 0 -> 1 has no reverse")
vipro_bad_scene(edges-file-commas "edges-file-commas.csv:2:5: network.edges_file: expected 2 values, found more than 4")
vipro_bad_scene(edges-file-missing "edges-file-missing.toml:3:14: network.edges_file: no such file: .*no-such-graph.csv")
# a .graphml edges_file: its errors at the GraphML file's line and column too
vipro_bad_scene(graphml-unknown-node "graphml-unknown-node.graphml:6:5: network.edges_file: the edge names the node '3', which is not in the graph")
vipro_bad_scene(graphml-weight "graphml-weight.graphml:7:7: network.edges_file: weight: expected a finite number > 0, found '-1'")
vipro_bad_scene(graphml-nesting "graphml-nesting.graphml:5:3: network.edges_file: </graph> closes <edge>")
vipro_bad_scene(graphml-doctype "graphml-doctype.graphml:2:1: network.edges_file: a DOCTYPE with an internal subset is not read")
vipro_bad_scene(optimal-feedback "optimal-feedback.toml:8:14: robots.assignment = \"optimal\" needs physics.coupling = \"reference\"")
vipro_bad_scene(optimal-lanes "optimal-lanes.toml:2:14: robots.assignment = \"optimal\" needs robots.mapping = \"plane\"")
vipro_bad_scene(controller-name "controller-name.toml:5:14: robots.controller: expected one of direct \\| navigate, found 'navigat' \\(did you mean 'navigate'\\?\\)")
vipro_bad_scene(protocol-law "protocol-law.toml:2:7: protocol.law: expected one of first-order . second-order, found 'third-order'")
vipro_bad_scene(protocol-damping-first-order "protocol-damping-first-order.toml:2:11: protocol.damping: only for law = .second-order.")
vipro_bad_scene(initial-velocities-first-order "initial-velocities-first-order.toml:6:14: initial.velocities: only a second-order law has velocities")
vipro_bad_scene(initial-velocities-count "initial-velocities-count.toml:9:14: initial.velocities: expected 3 entries .network.agents., found 2")
vipro_bad_scene(protocol-leader "protocol-leader.toml:2:10: protocol.leader: expected an integer in 0\\.\\.5, found 6")
vipro_bad_scene(protocol-noleader "protocol-noleader.toml:1:1: protocol.reference: the reference is the leader's; set protocol.leader")
vipro_bad_scene(protocol-dims "protocol-dims.toml:5:9: protocol.reference.value: expected a number \\(the state is 1-D\\)")
vipro_bad_scene(protocol-wp "protocol-wp.toml:5:12: protocol.reference.points: steps start at 0 and increase")
vipro_bad_scene(protocol-threshold "protocol-threshold.toml:2:13: protocol.threshold: only for trigger = \"event\"")
vipro_bad_scene(protocol-event-local "protocol-event-local.toml:4:11: protocol.trigger = \"event\": a local or age gain reads what each link holds")
# every rule of event-triggered sending, at its key (core/trigger_rules.cpp and the scene's own)
vipro_bad_scene(protocol-event-disk "protocol-event-disk.toml:8:11: protocol.trigger = \"event\": not on topology = \"disk\" for now")
vipro_bad_scene(protocol-own-term-links "protocol-own-term-links.toml:5:12: protocol.own_term = \"broadcast\": under the uniform delay only")
vipro_bad_scene(protocol-event-threshold "protocol-event-threshold.toml:3:24: protocol.threshold_decay_rate: expected a number in .0, 1000000., found -0.5")
vipro_bad_scene(protocol-event-feedback "protocol-event-feedback.toml:5:12: physics.coupling = \"feedback\": with protocol.trigger = \"event\"")
vipro_bad_scene(protocol-saved-above "protocol-saved-above.toml:2:15: expect.saved_above: messages are saved only with protocol.trigger = \"event\"")
vipro_cli("bad scene: an event rule broken from --set" ARGS run --set "protocol.trigger=\"event\"" --set "gain.mode=\"local\""
  --out ${cli_work}/bad-event-set EXIT 2
  STDERR "--set\\[1\\] 'protocol.trigger=\"event\"':1:18: protocol.trigger = \"event\": a local or age gain"
  ABSENT ${cli_work}/bad-event-set)
vipro_bad_scene(protocol-exp "protocol-exp.toml:2:20: expect.reference_within: needs a leader")
vipro_bad_scene(connected-without-radio "connected-without-radio.toml:2:19: expect.stays_connected: the connectivity is measured with network.radio or network.link_timeout")
vipro_bad_scene(connectivity-every-fixed "connectivity-every-fixed.toml:2:22: network.connectivity_every: the connectivity is measured with network.radio or network.link_timeout")
vipro_bad_scene(figure-format "figure-format.toml:2:26: render.figure_formats: expected \"png\", \"svg\" or \"pdf\", found a string \\('eps'\\)")
vipro_bad_scene(figure-format-twice "figure-format-twice.toml:2:26: render.figure_formats: \"svg\" is listed twice")
vipro_bad_scene(figure-size "figure-size.toml:2:21: render.figure_size: expected inches from 1 to 40")
vipro_bad_scene(figure-dpi "figure-dpi.toml:3:14: render.figure_dpi: a PNG of more than 20000 pixels across")
vipro_bad_scene(non-utf8 "non-utf8.toml:1:[0-9]+: not valid TOML: .*[uU][tT][fF]-8")
# issue 27, never crash on input: what toml++, stb_image or Box2D would crash on, refused at its key
vipro_bad_scene(box-tiny "box-tiny.toml:10:8: obstacle\\[0\\].size: the box: two of its corners \\(0 and 1\\) are 2 mm apart.*b2_linearSlop = 5 mm")
vipro_bad_scene(polygon-tiny "polygon-tiny.toml:9:10: obstacle\\[0\\].points: two of its corners .* b2_linearSlop")
vipro_bad_scene(chassis-tiny "chassis-tiny.toml:8:10: robots.length: the chassis' side is 1e-06 mm.*b2_linearSlop")
vipro_bad_scene(map-fine "map-fine.toml:9:14: physics.map: a box of the map's occupied cells \\(0.002 m a pixel\\).*b2_linearSlop")
vipro_bad_scene(map-too-many-boxes "map-too-many-boxes.toml:8:9: physics.map.image: .*more than the 20000 obstacle parts a scene may have")
vipro_bad_scene(map-truncated "map-truncated.toml:8:9: physics.map.image: '.*map-truncated.pgm' is truncated: 50 bytes of pixels, where 10 x 10 pixels need 100")
vipro_bad_scene(map-maxval0 "map-maxval0.toml:8:9: physics.map.image: '.*map-maxval0.pgm' has maxval 0 in its header; it must be 1 to 65535")
# robots off the map are outside the room it draws; its walls are named as the map's, not "obstacle N"
vipro_bad_scene(map-start-outside "map-start-outside.toml:10:9: robot 0's start \\(-3, 1\\) m is outside the map .*room.pgm \\(x 0 \\.\\. 3, y 0 \\.\\. 2 m\\)")
vipro_bad_scene(map-drawn-start-outside "map-drawn-start-outside.toml:8:1: physics.map: robot 0's start \\(10.74, 0.8126\\) m is outside the map")
vipro_bad_scene(map-start-in-wall "map-start-in-wall.toml:10:9: robot 0's start \\(0.02, 0.02\\) m is 0 m from a wall of the map \\(its occupied cells at x 0 \\.\\. 3, y 0 \\.\\. 0.1 m\\)")
vipro_bad_scene(map-drawn-start-in-wall "map-drawn-start-in-wall.toml:13:1: physics.map: robot 0 starts at \\(0.03681, 1.016\\) m, 0 m from a wall of the map \\(its occupied cells at x 0 \\.\\. 0.1, y 0.1 \\.\\. 1.9 m\\)")
# [[robot]] goals the navigator finds no way to (a closed pen, a gap the clearance closes): at the goal
vipro_bad_scene(goal-in-pen "goal-in-pen.toml:18:22: robot 0's goal 1 \\(2, 0\\) m: no path from its goal 0 \\(0, 1\\) to it: the goal is enclosed by walls / obstacles .*at the planner's clearance of 0.155 m")
vipro_bad_scene(goal-past-narrow-gap "goal-past-narrow-gap.toml:21:8: robot 0's goal 0 \\(2, 0\\) m: no path from its start \\(-2, 0\\) to it: every gap between them is narrower than the planner's clearance of 0.155 m")
# a start on the map's unknown (grey) cells: no wall, so a warning at the start's key, and the run goes on
vipro_cli("a start on a map's unknown cell is warned about at its key" ARGS run ${good}/map-grey.toml --no-render
  --out ${cli_work}/map-grey EXIT 0 CLEAN ${cli_work}/map-grey
  STDERR "warning: .*map-grey.toml:11:9: robot 0's start \\(1.6, 0.5\\) m is on an unknown \\(grey\\) cell of the map")
vipro_bad_scene(map-negative "map-negative.toml:8:9: physics.map.image: '.*map-negative.pgm' has a negative width in its header")
vipro_bad_scene(dotted-key "dotted-key.toml:2:1: a dotted key or table name of more than 32 parts")
vipro_bad_scene(nesting "nesting.toml:2:37: arrays or inline tables nested more than 32 deep")
vipro_bad_scene(long-key "long-key.toml:3:1: a key longer than 128 characters: 'k+\\.\\.\\. \\(129 characters\\)'")
vipro_bad_scene(start-far "start-far.toml:5:8: initial.high: robot 0 would start at .* beyond ±1e6 m")
vipro_bad_scene(name-long "name-long.toml:2:8: name: 300 characters, above 200 \\(it names the output folder")

vipro_cli("missing scene file" ARGS run ${bad}/no-such.toml --out ${cli_work}/bad-missing
  EXIT 2 STDERR "no-such.toml: cannot read the scene file: No such file or directory" ABSENT ${cli_work}/bad-missing)
vipro_cli("sweep refuses a scene that is no regular file, and does not read it forever" ARGS sweep /dev/zero
  --vary seed=0:1 --out ${cli_work}/bad-sweep-zero.csv EXIT 2
  STDERR "/dev/zero: is not a regular file, expected a scene file" ABSENT ${cli_work}/bad-sweep-zero.csv)
vipro_cli("scene path is a folder" ARGS run ${bad} --out ${cli_work}/bad-folder
  EXIT 2 STDERR "bad: is a folder, expected a scene file" ABSENT ${cli_work}/bad-folder)
vipro_cli("--set without a value" ARGS run --set network.delay --out ${cli_work}/bad-set1
  EXIT 2 STDERR "--set\\[1\\] 'network.delay':1:1: expected KEY=VALUE" ABSENT ${cli_work}/bad-set1)
vipro_cli("--set with a wrong type" ARGS run --set network.delay=abc --out ${cli_work}/bad-set2
  EXIT 2 STDERR "--set\\[1\\] 'network.delay=abc':1:15: network.delay: expected an integer, found a string \\('abc'\\)"
  ABSENT ${cli_work}/bad-set2)
string(REPEAT ".a" 32 set_parts)
vipro_cli("--set with a dotted key of 33 parts" ARGS run --set a${set_parts}=1 --out ${cli_work}/bad-set-parts
  EXIT 2 STDERR "--set\\[1\\] 'a(\\.a)+=1':1:1: a dotted key or table name of more than 32 parts"
  ABSENT ${cli_work}/bad-set-parts)
vipro_cli("--set of a start beyond 1e6 m names the key" ARGS run --set robots.scale=1e6 --out ${cli_work}/bad-set-far
  EXIT 2 STDERR "--set\\[1\\] 'robots.scale=1e6':1:14: robots.scale: robot 0 would start at .* beyond ±1e6 m"
  ABSENT ${cli_work}/bad-set-far)
vipro_cli("--set of a value that is no TOML value names the key, not the parser's words" ARGS run --set name=../x
  --out ${cli_work}/bad-set-word EXIT 2
  STDERR "--set\\[1\\] 'name=\\.\\./x':1:6: not a valid KEY=VALUE: name: '\\.\\./x' is no TOML value; write a string in quotes \\(name=\"\\.\\.\\.\"\\)"
  ABSENT ${cli_work}/bad-set-word)
vipro_cli("--set of a value toml++ cannot read says no parser's words" ARGS run --set gain.value=1.2.3
  --out ${cli_work}/bad-set-float EXIT 2 STDERR "^--set\\[1\\] 'gain.value=1.2.3':1:12: not a valid KEY=VALUE: gain.value: '1.2.3' is no TOML value[^\n]*\n$"
  ABSENT ${cli_work}/bad-set-float)
vipro_cli("--set of a float beyond a double says so, not 'no TOML value'" ARGS run --set network.delay=1e400
  --out ${cli_work}/bad-set-huge EXIT 2
  STDERR "^--set\\[1\\] 'network.delay=1e400':1:15: not a valid KEY=VALUE: network.delay: '1e400' is beyond a double's range[^\n]*\n$"
  ABSENT ${cli_work}/bad-set-huge)
vipro_cli("--set of an integer beyond 64 bits says so" ARGS run --set network.delay=1180591620717411303424
  --out ${cli_work}/bad-set-long EXIT 2
  STDERR "'1180591620717411303424' is an integer beyond 64 bits" ABSENT ${cli_work}/bad-set-long)
vipro_cli("a state beyond 1e300 is printed short" ARGS run --set "initial.values=[1e308,1,1,1,1,1]"
  --out ${cli_work}/bad-set-state EXIT 2 STDERR "states must lie within ±1e300 [^\n]*; found 1e\\+308\n$"
  ABSENT ${cli_work}/bad-set-state)
vipro_cli("--set of an unknown key" ARGS run --set gain.vlaue=0.1 --out ${cli_work}/bad-set3
  EXIT 2 STDERR "unknown key 'gain.vlaue' \\(did you mean 'gain.value'\\?\\)" ABSENT ${cli_work}/bad-set3)
vipro_cli("--set out of range" ARGS run --set steps=0 --out ${cli_work}/bad-set4
  EXIT 2 STDERR "--set\\[1\\] 'steps=0':1:7: steps: expected an integer in 1\\.\\." ABSENT ${cli_work}/bad-set4)
vipro_cli("bad input leaves earlier outputs untouched" ARGS run --set network.delay=-1 --out ${cli_work}/kept
  EXIT 2 STDERR "network.delay" KEEP ${cli_work}/kept/metrics.json)
vipro_cli("robots outside a fixed arena are refused at the key" ARGS run --set physics.arena_width=0.01
  --out ${cli_work}/bad-arena EXIT 2 STDERR "--set\\[1\\] 'physics.arena_width=0.01':1:21: physics.arena_width: robot 0 starts"
  ABSENT ${cli_work}/bad-arena)
vipro_cli("varying the seed of a random graph warns that the graph is redrawn" ARGS sweep --vary seed=0:1
  --set steps=20 --set "network.topology=\"random\"" --set network.p=0.5 --out ${cli_work}/seed-graph.csv EXIT 0
  STDERR "warning: --vary seed also redraws the random graph")
vipro_cli("unknown flag" ARGS run --bogus EXIT 2 STDERR "command line: .*--bogus")
vipro_cli("no subcommand" ARGS EXIT 2 STDERR "command line: ")
vipro_cli("--out names a file" ARGS run --out ${CMAKE_CURRENT_SOURCE_DIR}/run_case.cmake EXIT 2
  STDERR "run_case.cmake: exists and is not a folder")
vipro_cli("check refuses a folder with a bad scene before running any" ARGS check ${good} ${bad}/nan.toml
  EXIT 2 STDERR "nan.toml:2:7:" STDOUT "^$")

# --- commands that work ---------------------------------------------------------------------------
vipro_cli("help" ARGS --help EXIT 0 STDOUT "run.*check")
vipro_cli("version" ARGS --version EXIT 0 STDOUT "vipro ${PROJECT_VERSION}")
vipro_cli("run the built-in default" ARGS run --no-render --out ${cli_work}/default EXIT 0 CLEAN ${cli_work}/default
  STDOUT "first-hit   step 800.*settled     step 1419"
  EXPECT_FILES "${cli_work}/default/states.csv|${cli_work}/default/robots.csv|${cli_work}/default/metrics.json")
vipro_cli("metrics only when output.states = false" ARGS run --no-render --set output.states=false --out ${cli_work}/nostates
  EXIT 0 CLEAN ${cli_work}/nostates ABSENT ${cli_work}/nostates/states.csv EXPECT_FILES ${cli_work}/nostates/metrics.json)
vipro_cli("the paper's table" ARGS check ${PROJECT_SOURCE_DIR}/scenes/paper EXIT 0
  STDOUT "paper-constant-d00 +0 +constant 0.12 +58 +58 .*paper-constant-d50 +50 +constant 0.12 +none +none .*paper-adaptive-d50 +50 +adaptive \\[0.02, 0.12\\] +800 +1419 .*8 scenes: 8 passed, 0 failed")
vipro_cli("check writes the runs side by side" ARGS check ${PROJECT_SOURCE_DIR}/scenes/paper --figures ${cli_work}/figs
  --quiet EXIT 0 CLEAN ${cli_work}/figs EXPECT_FILES "${cli_work}/figs/check.png|${cli_work}/figs/check.svg")
vipro_cli("check --format chooses the check figure's formats" ARGS check ${PROJECT_SOURCE_DIR}/scenes/paper/01-constant-d00.toml
  --figures ${cli_work}/figs-pdf --format pdf --quiet EXIT 0 CLEAN ${cli_work}/figs-pdf
  EXPECT_FILES ${cli_work}/figs-pdf/check.pdf ABSENT ${cli_work}/figs-pdf/check.png)
vipro_cli("check refuses an unknown figure format" ARGS check ${PROJECT_SOURCE_DIR}/scenes/paper --figures ${cli_work}/figs-eps
  --format eps EXIT 2 STDERR "--format: 'eps': expected png, svg or pdf" ABSENT ${cli_work}/figs-eps)
vipro_cli("the examples" ARGS check ${PROJECT_SOURCE_DIR}/scenes/examples EXIT 0 STDOUT " 0 failed")
# the navigation scenes that meet their targets today (tests/regression/pending.txt lists the others)
set(navigation_holding doorway doorway-counterflow noisy-feedback rendezvous-10 rendezvous-20 circle-16 circle-64 corridor-crossing intersection)
list(TRANSFORM navigation_holding PREPEND ${PROJECT_SOURCE_DIR}/scenes/navigation/)
list(TRANSFORM navigation_holding APPEND .toml)
vipro_cli("the navigation examples" ARGS check ${navigation_holding} EXIT 0 STDOUT "9 scenes: 9 passed, 0 failed")
vipro_cli("the radio examples" ARGS check ${PROJECT_SOURCE_DIR}/scenes/radio EXIT 0 STDOUT " 0 failed")
vipro_cli("the protocol examples" ARGS check ${PROJECT_SOURCE_DIR}/scenes/protocols EXIT 0 STDOUT " 0 failed")
vipro_cli("a radio run writes network.csv" ARGS run ${PROJECT_SOURCE_DIR}/scenes/radio/split.toml --no-render
  --out ${cli_work}/radio-split EXIT 0 CLEAN ${cli_work}/radio-split
  STDOUT "connected at 0 % of the steps, first split at step 0" EXPECT_FILES ${cli_work}/radio-split/network.csv)
vipro_cli("a radio run draws connectivity.png" ARGS run ${PROJECT_SOURCE_DIR}/scenes/radio/connected.toml
  --set render.frames=false --set render.video=false --out ${cli_work}/radio-figure EXIT 0 CLEAN ${cli_work}/radio-figure
  EXPECT_FILES ${cli_work}/radio-figure/connectivity.png)
vipro_cli("render.figure_formats chooses the figures' formats" ARGS run ${PROJECT_SOURCE_DIR}/scenes/navigation/doorway.toml
  --set render.frames=false --set render.video=false "--set=render.figure_formats=[\"pdf\"]" --set render.figure_size=[3.5,2.5]
  --out ${cli_work}/pdf-figures EXIT 0 CLEAN ${cli_work}/pdf-figures ABSENT ${cli_work}/pdf-figures/states.png
  STDOUT "figures states, xy, disagreement, gain, paths, tracking \\(pdf\\)"
  EXPECT_FILES "${cli_work}/pdf-figures/states.pdf|${cli_work}/pdf-figures/xy.pdf|${cli_work}/pdf-figures/paths.pdf|${cli_work}/pdf-figures/tracking.pdf")
vipro_cli("a failed expectation exits 1" ARGS check ${good}/wrong-expectation.toml EXIT 1
  STDERR "expected converged = true, found first-hit none" STDOUT "1 scenes: 0 passed, 1 failed")
# output_limit_gib bounds what a run writes: asked of `vipro run`, not of check and sweep, which
# write none of a run's files
vipro_cli("a run above output_limit_gib is refused" ARGS run ${good}/output-limit.toml --out ${cli_work}/output-limit
  EXIT 2 STDERR "output-limit.toml:4:9: this run would write about .* above output_limit_gib = 1e-09"
  ABSENT ${cli_work}/output-limit)
vipro_cli("check does not ask output_limit_gib" ARGS check ${good}/output-limit.toml EXIT 0
  STDOUT "1 scenes: 1 passed, 0 failed")
# a sweep leaves the robots out unless --with-physics: a scene whose [[robot]] tables need them is
# refused with what to do, not with physics.enabled, a key the user never set
vipro_cli("a sweep of a scene that needs its robots says --with-physics" ARGS sweep
  ${PROJECT_SOURCE_DIR}/scenes/navigation/doorway-counterflow.toml --vary robots.safety_margin=0.03,0.3 --set steps=20
  --out ${cli_work}/sweep-needs-robots/sweep.csv
  EXIT 2 STDERR "doorway-counterflow.toml:[0-9]+:[0-9]+: .*leaves the robots out unless --with-physics" ABSENT ${cli_work}/sweep-needs-robots)
vipro_cli("sweep does not ask output_limit_gib" ARGS sweep ${good}/output-limit.toml --vary network.delay=0:1
  --out ${cli_work}/output-limit-sweep/sweep.csv --quiet EXIT 0 CLEAN ${cli_work}/output-limit-sweep
  EXPECT_FILES ${cli_work}/output-limit-sweep/sweep.csv)
# --quiet prints nothing but errors: a run that fails its [expect] says why on stderr, in one line
vipro_cli("a quiet run says which expectation failed" ARGS run ${good}/wrong-expectation.toml --no-render
  --set physics.enabled=false --quiet --out ${cli_work}/quiet-wrong EXIT 1 CLEAN ${cli_work}/quiet-wrong
  STDOUT "^$" STDERR "wrong-expectation.toml: .expect. not met: expected converged = true, found first-hit none")
vipro_cli("a quiet run says which expectation it could not check" ARGS run ${good}/physics-off-expectations.toml
  --quiet --out ${cli_work}/quiet-physics-off EXIT 1 CLEAN ${cli_work}/quiet-physics-off STDOUT "^$"
  STDERR "physics-off-expectations.toml: .expect. not met: max_robot_contacts, all_arrived not checked \\(physics off\\)")
# physical expectations with the physics off: said once, "not checked", and no pass (exit 1)
vipro_cli("physical expectations without robots are not checked and do not pass" ARGS run
  ${good}/physics-off-expectations.toml --out ${cli_work}/physics-off EXIT 1 CLEAN ${cli_work}/physics-off
  STDOUT "final δ 0.0[0-9]+ +pass.  expect      max_robot_contacts, all_arrived +not checked \\(physics off\\).  wrote")
vipro_cli("check counts a scene it could not check apart" ARGS check ${good}/physics-off-expectations.toml EXIT 1
  STDOUT "not checked.1 scenes: 0 passed, 0 failed, 1 not checked"
  STDERR "physics-off-expectations.toml: max_robot_contacts, all_arrived not checked \\(physics off\\)")
vipro_cli("a run whose δ grows below τ is unstable and exits 1" ARGS run ${good}/grows-below-threshold.toml
  --out ${cli_work}/grows EXIT 1 CLEAN ${cli_work}/grows STDOUT "verdict     unstable"
  STDERR "the run is unstable \\(δ's envelope changes by a factor 1.1 per step")
# unstable for ending above δ(0), its envelope flat: the reason first, never "a factor 1 per step"
vipro_cli("a run blown apart says it ended above δ(0), not that δ grew by a factor 1" ARGS run
  ${good}/blown-apart.toml --no-render --quiet --out ${cli_work}/blown-apart EXIT 1 CLEAN ${cli_work}/blown-apart
  STDERR "the run is unstable \\(δ ended at [0-9.e+]+, above δ\\(0\\) = 3.8895; δ's envelope is flat over the last 40 steps\\)")
vipro_cli("an expected unstable verdict passes" ARGS run ${good}/grows-below-threshold.toml --quiet
  --set "expect.verdict=\"unstable\"" --out ${cli_work}/grows-expected EXIT 0 CLEAN ${cli_work}/grows-expected)
vipro_cli("check shows the verdict and fails an unexpected one" ARGS check ${good}/grows-below-threshold.toml
  EXIT 1 STDOUT "grows-below-threshold .* unstable .*FAIL \\(unstable\\)" STDERR "found verdict unstable")
vipro_cli("an unexpected divergence exits 1" ARGS run ${good}/diverges.toml --out ${cli_work}/diverges --quiet
  EXIT 1 CLEAN ${cli_work}/diverges STDERR "diverged at step [0-9]+")

add_test(NAME "cli: two runs give byte-identical outputs"
  COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> "-DARGS=run|--set|network.delay=70|--set|steps=400|--set|render.width=320|--set|render.height=180"
    "-DFILES=states.csv|robots.csv|metrics.json|frames/frame_000050.png|states.png|disagreement.png|video.mp4" -DWORK=${cli_work}/determinism
    -P ${CMAKE_CURRENT_SOURCE_DIR}/same_files.cmake)
add_test(NAME "cli: vipro plot RUN_DIR redraws a run's figures byte for byte"
  COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> -DSCENE=${PROJECT_SOURCE_DIR}/scenes/examples/obstacles.toml
    "-DFILES=states.png|states.svg|states.pdf|xy.svg|disagreement.png|gain.pdf|paths.png|paths.svg|tracking.svg"
    -DWORK=${cli_work}/replot -P ${CMAKE_CURRENT_SOURCE_DIR}/replot.cmake)
add_test(NAME "cli: vipro plot RUN_DIR redraws a radio run's connectivity byte for byte"
  COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> -DSCENE=${PROJECT_SOURCE_DIR}/scenes/radio/split.toml
    "-DFILES=connectivity.png|connectivity.svg|states.png|xy.png" -DWORK=${cli_work}/replot-radio -P ${CMAKE_CURRENT_SOURCE_DIR}/replot.cmake)
# a run's --set are metrics.json's overrides, and vipro plot redraws with them: the paths over the
# 12 m arena of --set physics.arena_width=12, not the default scene's fitted one
add_test(NAME "cli: vipro plot RUN_DIR redraws with the run's --set overrides"
  COMMAND sh -c "d='${cli_work}/replot-set'; rm -rf \"$d\"; '$<TARGET_FILE:vipro>' run --quiet --set steps=60 --set physics.arena_width=12 --set render.frames=false --set render.video=false '--set=render.figure_formats=[\"svg\"]' --out \"$d/run\" && '$<TARGET_FILE:vipro>' plot \"$d/run\" --format svg --out \"$d/plot\" --quiet && cmp \"$d/run/paths.svg\" \"$d/plot/paths.svg\"")
# output_limit_gib's estimate is not below what the run writes (robots.csv, states.csv,
# network.csv, messages.csv, graph.csv): a limit at the written total refuses the run
foreach(case IN ITEMS "navigation/rendezvous-10.toml|" "navigation/doorway.toml|"
        "paper/07-adaptive-d50.toml|" "radio/disk.toml|--set|output.messages=true|--set|steps=400"
        "../tests/cli/good/tiny-states.toml|")
  string(REPLACE "|" ";" parts "${case}")
  list(POP_FRONT parts scene)
  string(REPLACE ";" "|" rest "${parts}")
  get_filename_component(stem "${scene}" NAME_WE)
  add_test(NAME "cli: output_limit_gib at what ${stem} writes refuses it"
    COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> -DSCENE=${PROJECT_SOURCE_DIR}/scenes/${scene} "-DARGS=${rest}"
      -DWORK=${cli_work}/output-estimate-${stem} -P ${CMAKE_CURRENT_SOURCE_DIR}/output_estimate.cmake)
endforeach()
add_test(NAME "cli: reference coupling leaves states.csv as the run without physics"
  COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> "-DARGS=run|--no-render|--set|network.delay=20"
    "-DARGS_B=run|--no-render|--set|network.delay=20|--set|physics.enabled=false"
    "-DFILES=states.csv" -DWORK=${cli_work}/reference-coupling
    -P ${CMAKE_CURRENT_SOURCE_DIR}/same_files.cmake)

# --- sweeps ---------------------------------------------------------------------------------------
vipro_cli("plot draws a sweep's column against a key, by group" ARGS plot ${PROJECT_SOURCE_DIR}/tests/cli/good/sweep.csv
  --x network.delay --y convergence_step --group gain.mode --format pdf --format png --out ${cli_work}/sweep-plot/delay
  EXIT 0 CLEAN ${cli_work}/sweep-plot STDOUT "wrote .*delay.pdf, .*delay.png"
  EXPECT_FILES "${cli_work}/sweep-plot/delay.pdf|${cli_work}/sweep-plot/delay.png")
vipro_cli("plot reads a CSV saved with a byte-order mark" ARGS plot ${PROJECT_SOURCE_DIR}/tests/cli/good/sweep-bom.csv
  --x network.delay --y convergence_step --out ${cli_work}/sweep-bom-plot/delay
  EXIT 0 CLEAN ${cli_work}/sweep-bom-plot STDOUT "wrote .*delay.png" EXPECT_FILES "${cli_work}/sweep-bom-plot/delay.png")
vipro_cli("plot reads a sweep's summary" ARGS plot ${PROJECT_SOURCE_DIR}/tests/cli/good/sweep.summary.csv
  --x network.delay --y first_hit --group gain.mode --log-y --out ${cli_work}/sweep-summary-plot/first_hit
  EXIT 0 CLEAN ${cli_work}/sweep-summary-plot EXPECT_FILES "${cli_work}/sweep-summary-plot/first_hit.svg")
vipro_cli("plot names the columns a sweep has" ARGS plot ${PROJECT_SOURCE_DIR}/tests/cli/good/sweep.csv
  --x network.dealy --y convergence_step --out ${cli_work}/sweep-plot-bad/x EXIT 2
  STDERR "--x: 'network.dealy' is not a column of .*sweep.csv \\(its columns: run, network.delay, gain.mode, seed, "
  ABSENT ${cli_work}/sweep-plot-bad)
# a control byte in a plotted field (ESC, NUL) is refused at its line and column, quoted escaped as
# every message quotes a file (no [ in a regex here, as above)
vipro_cli("plot refuses an escape byte in a plotted field" ARGS plot ${bad}/sweep-control.csv --x network.delay
  --y convergence_step --out ${cli_work}/sweep-control/x EXIT 2 ABSENT ${cli_work}/sweep-control
  STDERR "sweep-control.csv:3:6: 'convergence_step': the field '58.x1b.31m' holds a control byte")
vipro_cli("plot refuses a NUL in a field of words" ARGS plot ${bad}/sweep-nul.csv --x network.delay
  --y verdict --out ${cli_work}/sweep-nul/x EXIT 2 ABSENT ${cli_work}/sweep-nul
  STDERR "sweep-nul.csv:5:15: 'verdict': the field 'settled.x00x' holds a control byte")
vipro_cli("plot of a sweep needs --y" ARGS plot ${PROJECT_SOURCE_DIR}/tests/cli/good/sweep.csv --x network.delay
  --out ${cli_work}/sweep-plot-noy/x EXIT 2 STDERR "--y: plotting a sweep needs --y COLUMN" ABSENT ${cli_work}/sweep-plot-noy)
vipro_cli("plot refuses a folder that is no run" ARGS plot ${PROJECT_SOURCE_DIR}/scenes --out ${cli_work}/plot-no-run
  EXIT 2 STDERR "metrics.json: no metrics.json: not a folder vipro run wrote" ABSENT ${cli_work}/plot-no-run)
vipro_cli("plot refuses a missing source" ARGS plot ${cli_work}/no-such-sweep.csv EXIT 2 STDERR "no-such-sweep.csv: no such file or folder")
set(sweep_args "${PROJECT_SOURCE_DIR}/scenes/paper/07-adaptive-d50.toml|--vary|network.delay=20,50|--vary|seed=0:149")
add_test(NAME "cli: a sweep gives byte-identical CSVs with 1 and 2 threads"
  COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> "-DARGS=sweep|${sweep_args}|--jobs|1"
    "-DARGS_B=sweep|${sweep_args}|--jobs|2" "-DFILES=sweep.csv|sweep.summary.csv" -DWORK=${cli_work}/sweep-threads
    -DOUT_IS_FILE=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/same_files.cmake)
add_test(NAME "cli: a killed sweep resumes with no duplicate and no missing row"
  COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> "-DARGS=${PROJECT_SOURCE_DIR}/scenes/paper/07-adaptive-d50.toml|--vary|network.delay=20,50,70|--vary|seed=0:2999|--jobs|2"
    -DWORK=${cli_work}/sweep-resume -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep_resume.cmake)
add_test(NAME "cli: a sweep records a seed whose starts are inside an obstacle as refused and goes on"
  COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> -DSCENE=${PROJECT_SOURCE_DIR}/scenes/examples/obstacles.toml
    -DWORK=${cli_work}/sweep-refused -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep_refused.cmake)
add_test(NAME "cli: vipro plot draws every numeric and word column of a physics sweep"
  COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> -DSCENE=${PROJECT_SOURCE_DIR}/scenes/examples/obstacles.toml
    -DWORK=${cli_work}/plot-every-column -P ${CMAKE_CURRENT_SOURCE_DIR}/plot_every_column.cmake)
vipro_cli("sweep rejects a bad --vary before writing" ARGS sweep --vary seed=5:x --out ${cli_work}/bad-sweep/s.csv
  EXIT 2 STDERR "--vary\\[1\\] 'seed=5:x':1:6: expected LO:HI" ABSENT ${cli_work}/bad-sweep)
vipro_cli("sweep rejects a bad value in a list before writing" ARGS sweep --vary network.delay=1,-4 --out ${cli_work}/bad-sweep2/s.csv
  EXIT 2 STDERR "network.delay: expected an integer in 0" ABSENT ${cli_work}/bad-sweep2)
vipro_cli("analyze prints the spectral radius" ARGS analyze --set gain.mode=constant --set network.delay=0
  EXIT 0 STDOUT "λ₂ = 1, λ_max = 4.*constant    a = 0.12: ρ = 0.88 ")
# the scene's gain as given: 0.49999999 at 6 digits read as the critical 0.5 printed above it
vipro_cli("analyze prints the scene's gain as it was given, not rounded to the critical one" ARGS analyze
  --set gain.mode=constant --set gain.value=0.49999999 --set network.delay=0 --set network.agents=6
  EXIT 0 STDOUT "below a = 0.5 .*constant    a = 0.49999999: ρ = ")
# a disk's range of 1e300 is the radio without a range: refused at the range, not at the topology
vipro_cli("a disk's range of 1e300 is refused at the range key" ARGS run ${PROJECT_SOURCE_DIR}/tests/distributed/disk.toml
  --set network.radio.range=1e300 --no-render --out ${cli_work}/disk-range-1e300 EXIT 2 CLEAN ${cli_work}/disk-range-1e300
  STDERR "'network.radio.range=1e300':1:21: network.radio.range: a disk needs a range below 1e300")
vipro_cli("analyze writes a stability map" ARGS analyze --map gain=0.01:0.3:12 --map delay=0:30:7 --out ${cli_work}/map
  EXIT 0 CLEAN ${cli_work}/map EXPECT_FILES "${cli_work}/map/stability.csv|${cli_work}/map/stability.png")
# output_limit_gib bounds a run's files; analyze writes none of them, so it is no reason to refuse
# (the same scene is refused by run: "too many messages" above)
vipro_cli("analyze does not ask output_limit_gib, which bounds a run's files" ARGS analyze --set gain.mode=constant
  --set network.delay=0 --set output_limit_gib=0.000001 EXIT 0 STDOUT "measured    first-hit 58, settled 58")
vipro_cli("run refuses the scene analyze takes, for its states.csv" ARGS run --set gain.mode=constant
  --set network.delay=0 --set output_limit_gib=0.000001 --out ${cli_work}/limit-run EXIT 2
  STDERR "above output_limit_gib = 1e-06" ABSENT ${cli_work}/limit-run)
# analyze is the tool that says whether a run fits: a run over memory_limit_gib gets "fits": false
# and the ranks it needs, exit 0 (it exited 2 with the run's refusal); only a graph and x(0) too
# large for analyze itself to hold are refused
vipro_cli("analyze reports a run over the memory limit, it does not refuse it" ARGS analyze --ranks 2 --json
  --set network.agents=200000 --set network.delay=3000 --set memory_limit_gib=1
  EXIT 0 STDOUT "\"fits\": false,[^}]*\"ranks_needed\": 5")
vipro_cli("analyze refuses a graph and x(0) it cannot hold" ARGS analyze --ranks 2 --set network.agents=200000
  --set memory_limit_gib=0.001 EXIT 2 STDERR "network.agents.*analyze holds the whole graph and x\\(0\\), about 0.0194 GiB")
# with --ranks R > 1 analyze says what the split run refuses, in its words (distributed::refusal):
# it said "fits": true of scenes mpirun -np R refuses (blocks of one agent, the robots, a radio on a
# fixed graph)
vipro_cli("analyze --ranks reports what the split run refuses" ARGS analyze --ranks 3 --json --set network.agents=5
  --set physics.enabled=false --set render.enabled=false --set steps=50 EXIT 0
  STDOUT "\"fits\": false,[^}]*\"split_refused\": \"this scene cannot run over 3 MPI ranks: [^\"]*blocks of fewer than 2 agents \\(5 agents over 3 ranks\\)")
vipro_cli("analyze --ranks reports the robots the split run refuses" ARGS analyze --ranks 2 --set steps=50
  EXIT 0 STDOUT "split run   refused: this scene cannot run over 2 MPI ranks: [^\n]*Box2D robots \\(physics.enabled\\)")
vipro_cli("analyze --ranks reports a split run that is not refused" ARGS analyze --ranks 2 --json --set network.agents=6
  --set physics.enabled=false --set render.enabled=false --set steps=50 EXIT 0
  STDOUT "\"fits\": true,[^}]*\"split_refused\": null")
# a scene that renders is judged as the split run is launched, with --no-render: its frames are no
# reason to say it does not fit
vipro_cli("analyze --ranks judges the split run without its frames" ARGS analyze --ranks 2 --json --set network.agents=6
  --set physics.enabled=false --set steps=50 EXIT 0
  STDOUT "\"fits\": true,[^}]*\"split_refused\": null")
# a disk's split run keeps every agent's history on every rank (not "loads the whole graph"), and
# its radio's links are not known before the run
vipro_cli("analyze --ranks of a disk says why no number of ranks fits" ARGS analyze ${PROJECT_SOURCE_DIR}/scenes/radio/disk.toml
  --ranks 4 --set physics.enabled=false --set render.enabled=false --set network.agents=2000 --set network.delay=3000
  --set memory_limit_gib=0.05 EXIT 0
  STDOUT "does not. no number of ranks fits it \\(a split disk run keeps every agent's delay history on every rank\\)\n *not counted: the radio's links")
# "delay" as metrics.json has it: null with per-link delays, and their range
vipro_cli("analyze's delay is null with per-link delays, as in metrics.json" ARGS analyze --json --set network.delay_min=10
  --set network.delay_max=20 --set steps=50 EXIT 0
  STDOUT "\"delay\": null,\n *\"delay_min\": 10,\n *\"delay_max\": 19,\n *\"per_link_delays\": true")
vipro_cli("analyze rejects a one-axis map" ARGS analyze --map gain=0.01:0.3:12 EXIT 2 STDERR "needs both")
vipro_cli("a small generated graph's run writes graph.csv" ARGS run ${PROJECT_SOURCE_DIR}/scenes/paper/01-constant-d00.toml --no-render
  --out ${cli_work}/graph-csv EXIT 0 CLEAN ${cli_work}/graph-csv STDOUT "wrote       states.csv, robots.csv, graph.csv, metrics.json"
  EXPECT_FILES ${cli_work}/graph-csv/graph.csv)
vipro_cli("output.graph_format = graphml writes graph.graphml instead of graph.csv" ARGS run
  ${PROJECT_SOURCE_DIR}/scenes/paper/01-constant-d00.toml --no-render --set steps=120 --set output.graph_format=graphml
  --out ${cli_work}/graph-graphml EXIT 0 CLEAN ${cli_work}/graph-graphml
  STDOUT "wrote       states.csv, robots.csv, graph.graphml, metrics.json" EXPECT_FILES ${cli_work}/graph-graphml/graph.graphml
  ABSENT ${cli_work}/graph-graphml/graph.csv)
# output.graph = "auto": a generated graph of more than 10^5 links, or a radio's, goes without it
vipro_cli("graph.csv is skipped for a large generated graph, and the summary says so" ARGS run --no-render
  --set network.agents=60000 --set steps=1 --set physics.enabled=false --set output.states=false
  --out ${cli_work}/graph-skip EXIT 0 CLEAN ${cli_work}/graph-skip
  STDOUT "wrote       metrics.json in .*graph.csv skipped \\(120000 links of a generated graph; output.graph = true writes it\\)"
  ABSENT ${cli_work}/graph-skip/graph.csv)
vipro_cli("output.graph = true writes a radio run's graph.csv" ARGS run ${PROJECT_SOURCE_DIR}/scenes/radio/split.toml --no-render
  --set output.graph=true --out ${cli_work}/graph-radio EXIT 0 CLEAN ${cli_work}/graph-radio
  EXPECT_FILES ${cli_work}/graph-radio/graph.csv)
vipro_cli("output.graph takes true, false or auto" ARGS run --set output.graph=\"yes\" --out ${cli_work}/graph-bad
  EXIT 2 STDERR "output.graph: expected true, false or \"auto\", found a string" ABSENT ${cli_work}/graph-bad)
vipro_cli("network.connectivity_every: the summary says the steps were sampled" ARGS run ${PROJECT_SOURCE_DIR}/scenes/radio/split.toml
  --no-render --set network.connectivity_every=5 --out ${cli_work}/radio-every EXIT 0 CLEAN ${cli_work}/radio-every
  STDOUT "connected at 0 % of the steps measured \\(every 5\\), first split at step 0")
vipro_cli("analyze refuses a second-order law" ARGS analyze ${PROJECT_SOURCE_DIR}/scenes/protocols/second-order-robots.toml
  --out ${cli_work}/analyze-second EXIT 2 STDERR "analyze models the first-order laws" ABSENT ${cli_work}/analyze-second)
# the general path (no mode decomposition) costs rows x N³ a gain: beyond 3e7 it is refused, not run for hours;
# the same graph at d = 0 decouples and is analysed
# It points at the key to change, file:line:column: from 63 agents on no delay > 0 fits, so the graph
# (random-graph.toml's topology, line 8); below, the delay (here a --set's), while a shorter one fits
vipro_cli("analyze refuses the general path beyond its limit" ARGS analyze ${PROJECT_SOURCE_DIR}/scenes/examples/random-graph.toml
  --set network.agents=63 --set network.delay=1 --map gain=0.01:0.02:2 --map delay=0:1:2 --out ${cli_work}/analyze-general
  EXIT 2 STDERR "random-graph.toml:8:12: analyze's general path \\(the neighbor law on an irregular graph at d > 0.*63 agents.*At 63 agents no delay > 0 fits it.*so the graph is what to change"
  ABSENT ${cli_work}/analyze-general)
vipro_cli("analyze's general-path refusal points at the delay while a shorter one fits" ARGS analyze
  ${PROJECT_SOURCE_DIR}/scenes/examples/random-graph.toml --set network.delay=100 --map gain=0.01:0.02:2 --map delay=0:1:2
  --out ${cli_work}/analyze-general-delay EXIT 2
  STDERR "^--set.1. 'network.delay=100':1:15: analyze's general path.*At 30 agents it takes delays up to 36 on this graph: network.delay is what to change"
  ABSENT ${cli_work}/analyze-general-delay)
vipro_cli("analyze's general-path refusal at a --map's largest delay points at it" ARGS analyze
  ${PROJECT_SOURCE_DIR}/scenes/examples/random-graph.toml --set network.delay=0 --map gain=0.01:0.02:2 --map delay=0:80:2
  --out ${cli_work}/analyze-general-map EXIT 2
  STDERR "^--map.2. 'delay=0:80:2':1:9: analyze's general path.*\\(at the map's largest delay\\)"
  ABSENT ${cli_work}/analyze-general-map)
vipro_cli("analyze's general-path refusal of per-link delays points at them" ARGS analyze --set network.topology=\"random\"
  --set network.agents=40 --set network.p=0.2 --set network.delay_min=5 --set network.delay_max=30
  EXIT 2 STDERR "^--set.4. 'network.delay_min=5':1:19: analyze's general path \\(per-link delays.*At 40 agents it takes per-link delays up to 10")
# check, analyze and plot are one-process commands: under a launcher of several they would do the
# same work in each (the launcher's environment is all they read, so no mpirun is needed here)
add_test(NAME "cli: check, analyze and plot refuse a launch over several MPI processes"
  COMMAND sh -c "v='$<TARGET_FILE:vipro>'; s='${PROJECT_SOURCE_DIR}/scenes/paper/01-constant-d00.toml'; \
    for c in check analyze plot; do \
      OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=0 \"$v\" $c \"$s\" >/dev/null 2>'${cli_work}/launch.err'; rc=$?; \
      test $rc -eq 2 || { echo \"$c: exit $rc\"; exit 1; }; \
      grep -q \"^vipro $c runs in one process, and was started as 2 MPI processes\" '${cli_work}/launch.err' || exit 1; \
      PMI_SIZE=3 PMI_RANK=1 \"$v\" $c \"$s\" >/dev/null 2>'${cli_work}/launch.err'; test $? -eq 2 || exit 1; \
      test ! -s '${cli_work}/launch.err' || { echo \"$c: rank 1 printed\"; exit 1; }; \
    done; OMPI_COMM_WORLD_SIZE=1 \"$v\" check \"$s\" >/dev/null")
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME "cli: a sweep over 2 MPI ranks writes the single-process CSV"
    COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
      "-DARGS=${PROJECT_SOURCE_DIR}/scenes/paper/07-adaptive-d50.toml|--vary|network.delay=20,50|--vary|seed=0:199"
      -DWORK=${cli_work}/sweep-mpi -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep.cmake)
endif()
if(TEST "cli: a sweep over 2 MPI ranks writes the single-process CSV")
  # OpenMPI leaks from plugins it has unloaded by exit (no module name for a suppression to match);
  # leak checks are off for this test only, memory-error checks stay on
  set_tests_properties("cli: a sweep over 2 MPI ranks writes the single-process CSV" PROPERTIES
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
add_test(NAME "cli: the same seed gives the same message trace"
  COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro>
    "-DARGS=run|${PROJECT_SOURCE_DIR}/scenes/examples/lossy-links.toml|--set|output.messages=true|--set|steps=600"
    "-DFILES=messages.csv|states.csv|metrics.json" -DWORK=${cli_work}/trace -P ${CMAKE_CURRENT_SOURCE_DIR}/same_files.cmake)
vipro_cli("a link that is not in the graph" ARGS run ${bad}/no-such-link.toml --out ${cli_work}/bad-link
  EXIT 2 STDERR "no-such-link.toml:3:1: network.link: there is no link from 0 to 3" ABSENT ${cli_work}/bad-link)
add_test(NAME "cli: SIGINT during a sweep flushes the finished rows, exits 130, and --resume completes it"
  COMMAND ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> "-DARGS=${PROJECT_SOURCE_DIR}/scenes/paper/07-adaptive-d50.toml|--vary|network.delay=20,50,70|--vary|seed=0:4999|--jobs|2"
    -DWORK=${cli_work}/sweep-int -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep_interrupt.cmake)

# --- faults while writing ---------------------------------------------------------------------------
set(small_render --set steps=40 --set render.width=160 --set render.height=96 --set render.every=4)
add_test(NAME "cli: without ffmpeg the frames are written, a message says why there is no video, exit 1"
  COMMAND ${CMAKE_COMMAND} -E env PATH=/nonexistent
    ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> "-DARGS=run|--set|steps=40|--set|render.width=160|--set|render.height=96|--out|${cli_work}/no-ffmpeg"
    -DEXIT=1 "-DSTDERR=video: ffmpeg is not on PATH .*: no video.mp4, PNG frames only" -DCLEAN=${cli_work}/no-ffmpeg
    "-DEXPECT_FILES=${cli_work}/no-ffmpeg/frames/frame_000010.png|${cli_work}/no-ffmpeg/states.png"
    -DABSENT=${cli_work}/no-ffmpeg/video.mp4 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_case.cmake)
add_test(NAME "cli: an ffmpeg that exits at once: a clear message, the run's outputs kept in OUT.incomplete, exit 1"
  COMMAND ${CMAKE_COMMAND} -E env PATH=${CMAKE_CURRENT_SOURCE_DIR}/fake-ffmpeg:/usr/bin:/bin
    ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> "-DARGS=run|--set|steps=40|--set|render.width=160|--set|render.height=96|--out|${cli_work}/ffmpeg-dies"
    -DEXIT=1 "-DSTDERR=video: (ffmpeg stopped taking frames|ffmpeg failed).*incomplete: they are in .*ffmpeg-dies.incomplete"
    -DCLEAN=${cli_work}/ffmpeg-dies.incomplete
    "-DEXPECT_FILES=${cli_work}/ffmpeg-dies.incomplete/frames/frame_000010.png|${cli_work}/ffmpeg-dies.incomplete/metrics.json"
    -DABSENT=${cli_work}/ffmpeg-dies -P ${CMAKE_CURRENT_SOURCE_DIR}/run_case.cmake)
add_test(NAME "cli: a quiet run whose video failed says so, exit 1"
  COMMAND ${CMAKE_COMMAND} -E env PATH=${CMAKE_CURRENT_SOURCE_DIR}/fake-ffmpeg:/usr/bin:/bin
    ${CMAKE_COMMAND} -DVIPRO=$<TARGET_FILE:vipro> "-DARGS=run|--quiet|--set|steps=40|--set|physics.enabled=false|--set|render.width=160|--set|render.height=96|--out|${cli_work}/ffmpeg-dies-quiet"
    -DEXIT=1 "-DSTDERR=video: (ffmpeg stopped taking frames|ffmpeg failed).*incomplete: they are in .*ffmpeg-dies-quiet.incomplete"
    -DCLEAN=${cli_work}/ffmpeg-dies-quiet.incomplete -DABSENT=${cli_work}/ffmpeg-dies-quiet -P ${CMAKE_CURRENT_SOURCE_DIR}/run_case.cmake)
add_test(NAME "cli: a full disk (ulimit -f) names the file and leaves nothing under its final name"
  COMMAND sh -c "rm -rf '${cli_work}/full'; ( ulimit -f 64; exec '$<TARGET_FILE:vipro>' run --no-render --set physics.enabled=false --out '${cli_work}/full' ) 2>'${cli_work}/full.err'; rc=$?; cat '${cli_work}/full.err'; test $rc -eq 1 && grep -q 'states.csv: write failed: File too large' '${cli_work}/full.err' && test ! -e '${cli_work}/full/states.csv' && ! ls -A '${cli_work}/full' | grep -q tmp")
add_test(NAME "cli: SIGINT during a run exits 130 and leaves no partial file"
  COMMAND sh -c "rm -rf '${cli_work}/int-run'; '$<TARGET_FILE:vipro>' run --quiet --no-render --set steps=10 --set physics.enabled=false --set output.states=false --out '${cli_work}/int-run' && cp '${cli_work}/int-run/metrics.json' '${cli_work}/int-run.old'; timeout --preserve-status -s INT 2 '$<TARGET_FILE:vipro>' run --no-render --set physics.enabled=false --set network.agents=100000 --set steps=1000000 --set output.every=1000 --out '${cli_work}/int-run' 2>'${cli_work}/int-run.err'; rc=$?; cat '${cli_work}/int-run.err'; test $rc -eq 130 && grep -q 'interrupted at step' '${cli_work}/int-run.err' && test ! -e '${cli_work}/int-run/states.csv' && cmp '${cli_work}/int-run/metrics.json' '${cli_work}/int-run.old' && ! ls -A '${cli_work}/int-run' | grep -q tmp")
vipro_cli("an output folder that cannot be created is named with the error" ARGS run --no-render --out /dev/null/sub
  EXIT 1 STDERR "/dev/null/sub: cannot create the output folder: Not a directory")
vipro_cli("a run that would write too much is refused before it starts" ARGS run --set network.agents=100000 --set steps=1000000
  --out ${cli_work}/too-big EXIT 2 STDERR "steps=1000000':1:7: this run would write about [0-9.e+]+ GiB \\(most of it robots.csv\\), above output_limit_gib = 20"
  ABSENT ${cli_work}/too-big)
vipro_cli("a message trace that would write too much is refused before it starts, naming output.messages" ARGS run
  --no-render --set physics.enabled=false --set output.states=false --set network.loss=0.1 --set output.messages=true
  --set steps=10000000 --set output_limit_gib=1 --out ${cli_work}/too-many-messages EXIT 2
  STDERR "steps=10000000':1:7: this run would write about [0-9.e+]+ GiB \\(most of it messages.csv\\), above output_limit_gib = 1. raise output_limit_gib.*output.messages"
  ABSENT ${cli_work}/too-many-messages)
vipro_cli("10^5 agents with d = 500 run" ARGS run --no-render --set physics.enabled=false --set output.states=false
  --set network.agents=100000 --set network.delay=500 --set steps=300 --quiet --out ${cli_work}/big-d EXIT 0
  CLEAN ${cli_work}/big-d EXPECT_FILES ${cli_work}/big-d/metrics.json)
vipro_cli("steps at the documented maximum with the default outputs are refused up front" ARGS run --set steps=1000000000
  --out ${cli_work}/max-steps EXIT 2 STDERR "steps=1000000000':1:7: this run would write about" ABSENT ${cli_work}/max-steps)
vipro_cli("a history beyond memory_limit_gib is refused up front, and the key raises it" ARGS run --set network.agents=10000000
  --set network.delay=1000 --out ${cli_work}/too-much-memory EXIT 2 STDERR "needs about .* GiB .*raise memory_limit_gib"
  ABSENT ${cli_work}/too-much-memory)
# a read-only file system (root ignores permission bits, so a read-only tmpfs stands in for a
# read-only folder); skipped where mounting is not allowed
add_test(NAME "cli: a read-only output folder is named with the error"
  COMMAND sh -c "d='${cli_work}/ro'; mkdir -p \"$d\"; mount -t tmpfs -o ro,size=1m tmpfs \"$d\" 2>/dev/null || { echo 'cannot mount: skipped'; exit 77; }; '$<TARGET_FILE:vipro>' run --no-render --set physics.enabled=false --out \"$d/out\" 2>\"$d.err\"; rc=$?; umount \"$d\"; cat \"$d.err\"; test $rc -eq 1 && grep -q \"$d/out: cannot create the output folder: Read-only file system\" \"$d.err\"")
set_tests_properties("cli: a read-only output folder is named with the error" PROPERTIES SKIP_RETURN_CODE 77)

# a run is a transaction on its output folder
foreach(case interrupted stale foreign concurrent root killed file-limit planted)
  add_test(NAME "cli: output folder transaction: ${case}"
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/output_transaction.sh $<TARGET_FILE:vipro> ${cli_work} ${case})
endforeach()

# vipro never damages what it did not write (issue 27, docs/outputs.md)
foreach(case frames kind tmp no-manifest manifest-escape rerun during read-only incomplete staging not-regular
             sweep-folder sweep-lock plot-reads)
  add_test(NAME "cli: never damages what vipro did not write: ${case}"
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/output_refusals.sh $<TARGET_FILE:vipro> ${cli_work} ${case}
      ${CMAKE_CURRENT_SOURCE_DIR}/fake-ffmpeg)
endforeach()

# SIGINT and SIGTERM at each phase (docs/outputs.md, "Interrupts"); the fake ffmpeg of
# slow-ffmpeg/ holds a phase open and says when it is in it
foreach(case encoding ctrl-c stuck figures load sweep-count sweep-seeds sweep-long-run sweep-validate)
  add_test(NAME "cli: interrupt: ${case}"
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/interrupts.sh $<TARGET_FILE:vipro> ${cli_work}
      ${CMAKE_CURRENT_SOURCE_DIR}/slow-ffmpeg ${case})
  set_tests_properties("cli: interrupt: ${case}" PROPERTIES SKIP_RETURN_CODE 77)
  set_property(TEST "cli: interrupt: ${case}" APPEND PROPERTY LABELS interrupt)
endforeach()

# small inputs that used to hang, crash or surprise (issue 13, item 7)
vipro_cli("a device is not a scene file" ARGS run /dev/zero --out ${cli_work}/dev-zero
  EXIT 2 STDERR "/dev/zero: is not a regular file, expected a scene file" ABSENT ${cli_work}/dev-zero)
vipro_cli("a --set holds one line" ARGS run "--set=steps=10\nseed=3" --out ${cli_work}/set-newline
  EXIT 2 STDERR "a --set holds one KEY=VALUE on one line" ABSENT ${cli_work}/set-newline)
vipro_cli("control characters in a claim are refused at their position" ARGS check ${bad}/claim-control.toml
  EXIT 2 STDERR "claim-control.toml:2:9: expect.claim: control characters are not allowed")
add_test(NAME "cli: a scene file named with a space gets a folder name from its stem"
  COMMAND sh -c "d='${cli_work}/spaced'; rm -rf \"$d\"; mkdir -p \"$d\"; cp '${PROJECT_SOURCE_DIR}/scenes/paper/01-constant-d00.toml' \"$d/my scene.toml\"; cd \"$d\" && '$<TARGET_FILE:vipro>' check \"my scene.toml\" | grep -q '1 scenes: 1 passed'")
foreach(cmd analyze check)
  if(cmd STREQUAL "analyze")
    set(args "analyze --set network.delay=15000")  # tens of seconds of Aberth sweeps
  else()
    set(args "check ${PROJECT_SOURCE_DIR}/scenes/examples/swarm-1000.toml --set steps=20000")  # minutes of work
  endif()
  add_test(NAME "cli: SIGINT ends ${cmd} with exit 130"
    COMMAND sh -c "timeout --preserve-status -s INT 3 '$<TARGET_FILE:vipro>' ${args} 2>'${cli_work}/int-${cmd}.err'; rc=$?; test $rc -eq 130 && grep -q interrupted '${cli_work}/int-${cmd}.err'")
endforeach()

# a font the user names is checked at its key, and read by FreeType, never by stb_truetype
foreach(font_case "font-text.txt|is not a TrueType or OpenType font" "font-random.ttf|not a font FreeType can read"
                  "no-such.ttf|no such file" "../bad|is not a regular file")
  string(REPLACE "|" ";" parts "${font_case}")
  list(GET parts 0 font)
  list(GET parts 1 why)
  vipro_cli("a broken font is an error at its key: ${font}" ARGS run --set "render.font=\"${bad}/${font}\""
    --set steps=5 --out ${cli_work}/font-${font} EXIT 2 STDERR "render.font[^\n]*${why}" ABSENT ${cli_work}/font-${font})
endforeach()
vipro_cli("/dev/zero is not a font" ARGS run --set "render.font=\"/dev/zero\"" --set steps=5 --out ${cli_work}/font-zero
  EXIT 2 STDERR "render.font: '/dev/zero' is not a regular file" ABSENT ${cli_work}/font-zero)
vipro_cli("a bad --vary value is named as the --vary's" ARGS sweep ${PROJECT_SOURCE_DIR}/scenes/paper/01-constant-d00.toml
  --vary seed=1:2 --vary network.delay=0:80:10 --out ${cli_work}/vary-label.csv
  EXIT 2 STDERR "--vary\\[2\\] network.delay, value '8.8888888888888893': network.delay: expected an integer.*write LO:HI:step=S, as in network.delay=0:80:step=10"
  ABSENT ${cli_work}/vary-label.csv)
vipro_cli("a seed range of N values between whole ends is refused at its first fraction" ARGS sweep
  ${PROJECT_SOURCE_DIR}/scenes/paper/01-constant-d00.toml --vary seed=0:8:10 --out ${cli_work}/vary-seed-spaced.csv
  EXIT 2 STDERR "--vary\\[1\\] seed, value '0.88888888888888884': seed: expected an integer.*LO:HI:step=S"
  ABSENT ${cli_work}/vary-seed-spaced.csv)
vipro_cli("--vary takes a step" ARGS sweep ${PROJECT_SOURCE_DIR}/scenes/paper/01-constant-d00.toml --set physics.enabled=false
  --vary network.delay=0:20:step=10 --out ${cli_work}/vary-step.csv EXIT 0
  EXPECT_FILES ${cli_work}/vary-step.csv STDOUT "3 runs")


# the README's set-up commands: .ci/run calls the test command verbatim, and the first command
# builds the program with the app presets
add_test(NAME "cli: .ci/run calls the README's test command verbatim"
  COMMAND sh -c "cmd=$(grep -E '^    bash tools/install-deps.sh && ' '${PROJECT_SOURCE_DIR}/README.md' | sed 's/^    //'); test -n \"$cmd\" && grep -qxF \"$cmd\" '${PROJECT_SOURCE_DIR}/.ci/run'")
add_test(NAME "cli: the README's first command builds the app preset"
  COMMAND sh -c "grep -qxF '    bash tools/install-deps.sh --app && cmake --preset app && cmake --build --preset app && build/app/vipro run' '${PROJECT_SOURCE_DIR}/README.md'")
# ... and that preset configures, plans vipro, and compiles at most half of what this build does
# (configured and planned only: ninja -n, nothing compiled)
if(CMAKE_GENERATOR STREQUAL "Ninja")
  add_test(NAME "cli: the app preset plans vipro in at most half the full build's compile commands"
    COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${cli_work}/app-preset -DFULL=${PROJECT_BINARY_DIR}
      -DNINJA=${CMAKE_MAKE_PROGRAM} -P ${CMAKE_CURRENT_SOURCE_DIR}/app_preset.cmake)
endif()

# a sweep's row for a seed does not depend on the seeds before it in the list: each seed draws
# its own links (lossy-links.toml has no link_seed) as a run of that seed alone does
add_test(NAME "cli: a sweep's row for a seed is the run of that seed alone"
  COMMAND sh -c "d='${cli_work}/seed-order'; rm -rf \"$d\"; mkdir -p \"$d\" && cd '${PROJECT_SOURCE_DIR}' && '$<TARGET_FILE:vipro>' sweep scenes/examples/lossy-links.toml --vary seed=1,2 --jobs 1 --out \"$d/both.csv\" >/dev/null 2>&1 && '$<TARGET_FILE:vipro>' sweep scenes/examples/lossy-links.toml --vary seed=2 --jobs 1 --out \"$d/two.csv\" >/dev/null 2>&1 && test \"$(sed -n 3p \"$d/both.csv\" | cut -d, -f2-)\" = \"$(sed -n 2p \"$d/two.csv\" | cut -d, -f2-)\"")

# start-up: libOSMesa (and the LLVM it brings, 71 ms of CPU before main) is loaded when the first
# frame is drawn, never linked; the frames tests above draw through that loading
add_test(NAME "cli: vipro does not link libOSMesa: it loads it when a frame is drawn"
  COMMAND sh -c "n=\$(readelf -d '$<TARGET_FILE:vipro>') && echo \"\$n\" | grep -q 'NEEDED.*libc\\.so' && ! echo \"\$n\" | grep -qi 'osmesa\\|libLLVM'")

# robots that all drive to [[robot]] goals follow no consensus: the summary does not call them coupled
vipro_cli("robots that all have goals are not called coupled" ARGS run ${PROJECT_SOURCE_DIR}/scenes/navigation/circle-16.toml
  --no-render --set steps=2 --out ${cli_work}/all-goals EXIT 1 CLEAN ${cli_work}/all-goals
  STDOUT "robots      driving to their goals, not coupled, 0.1 s of robot time")

# a disk radio's messages.csv counts against output_limit_gib (it did not: the run wrote 0.056 GiB
# past a 0.03 GiB limit)
vipro_cli("output_limit_gib refuses a disk radio's messages.csv" ARGS run ${PROJECT_SOURCE_DIR}/scenes/radio/disk.toml
  --no-render --set output.messages=true --set output_limit_gib=0.03 --out ${cli_work}/disk-messages
  EXIT 2 STDERR "disk.toml:[0-9]+:[0-9]+: this run would write about 0.0668 GiB \\(most of it messages.csv\\)" ABSENT ${cli_work}/disk-messages)

# metrics.json names the --set a run was given, as given and in order; --no-render, which changes
# no number, is not one of them
add_test(NAME "cli: metrics.json records the --set overrides as given, not --no-render"
  COMMAND sh -c "d='${cli_work}/overrides'; rm -rf \"$d\"; '$<TARGET_FILE:vipro>' run --quiet --no-render --set seed=0x9 --set steps=3 --set physics.enabled=false --out \"$d\" && tr -d ' \\n' < \"$d/metrics.json\" | grep -q '\"overrides\":\\[\"seed=0x9\",\"steps=3\",\"physics.enabled=false\"\\],' && grep -q '\"seed\": 9,' \"$d/metrics.json\"")

# the tests that take more than about ten seconds on a loaded 2-core machine: `ctest -LE slow`
# (the `fast` test preset) leaves them out of the edit-build-test loop
foreach(slow_test "the examples" "SIGINT during a sweep flushes the finished rows, exits 130, and --resume completes it"
    "a killed sweep resumes with no duplicate and no missing row" "output folder transaction: killed"
    "output folder transaction: file-limit" "output folder transaction: interrupted"
    "a sweep over 2 MPI ranks writes the single-process CSV" "10^5 agents with d = 500 run"
    "two runs give byte-identical outputs" "vipro plot RUN_DIR redraws a run's figures byte for byte"
    "vipro plot RUN_DIR redraws a radio run's connectivity byte for byte" "output folder transaction: stale"
    "never damages what vipro did not write: during" "never damages what vipro did not write: not-regular"
    "interrupt: stuck" "the app preset plans vipro in at most half the full build's compile commands")
  if(TEST "cli: ${slow_test}")
    set_property(TEST "cli: ${slow_test}" APPEND PROPERTY LABELS slow)
  endif()
endforeach()
