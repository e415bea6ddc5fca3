# A stop flag raised on a rank other than 0 after the last row, while rank 0 writes its outputs
# (a tester's SIGINT to rank 1 once the staging folder held metrics.json: mpirun exited 0 and the
# earlier outputs were replaced). The moment cannot be timed from outside, so the test-only
# VIPRO_TEST_STOP_AFTER_RUN=R has rank R raise SIGINT on itself once its run has ended whole, as it
# begins to wait for rank 0's commit (a rank that read its flag before that wait exits 0 here).
# Every rank must stop: mpirun exits 130, rank 0 says so once, the earlier outputs are as they
# were byte for byte, and nothing is left beside them. RANKS: "STOPPED of TOTAL" cases.
include(${CMAKE_CURRENT_LIST_DIR}/../cli/common.cmake)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(scene --no-render --quiet --set physics.enabled=false --set network.agents=24 --set network.delay=2 --set steps=30)
run_vipro("the earlier run" "${VIPRO}" run ${scene} --out "${WORK}/out")
function(tree_sums dir result)
  file(GLOB_RECURSE files RELATIVE "${dir}" "${dir}/*")
  list(SORT files)
  set(sums "")
  foreach(f ${files})
    file(SHA256 "${dir}/${f}" h)
    string(APPEND sums "${f} ${h}\n")
  endforeach()
  set(${result} "${sums}" PARENT_SCOPE)
endfunction()
tree_sums("${WORK}/out" before)
string(REPLACE "|" ";" cases "${RANKS}")
foreach(c ${cases})
  string(REPLACE " of " ";" c "${c}")
  list(GET c 0 stopped)
  list(GET c 1 total)
  # another seed: a run that went on would replace every file
  execute_process(COMMAND "${CMAKE_COMMAND}" -E env VIPRO_TEST_STOP_AFTER_RUN=${stopped}
      "${MPIEXEC}" -np ${total} --oversubscribe --allow-run-as-root "${VIPRO}" run ${scene} --set seed=9 --out "${WORK}/out"
    RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 60)
  set(what "rank ${stopped} of ${total} stopped after the last row")
  if(NOT rc EQUAL 130)
    message(FATAL_ERROR "${what}: mpirun exited ${rc}, expected 130\n${err}")
  endif()
  printed_once("${what}" "interrupted after the last step, while the outputs were written: this run's outputs were removed"
    "${err}")
  tree_sums("${WORK}/out" after)
  if(NOT after STREQUAL before)
    message(FATAL_ERROR "${what}: the earlier outputs changed:\n${before}\nnow:\n${after}")
  endif()
  only_output_beside("${what}" "${WORK}")
endforeach()
