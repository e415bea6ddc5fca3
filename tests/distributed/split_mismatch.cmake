# Ranks that loaded different scenes (mpirun's "A : B" form, one --set apart): a tester's
# network.delay=3 on one rank hung, seed=8 exited 0 with a states.csv neither run's. Every rank
# exits 2, rank 0 says once that the scenes differ, nothing is written. (The same scene on every
# rank runs: every other split test.)
include(${CMAKE_CURRENT_LIST_DIR}/../cli/common.cmake)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(scene --no-render --quiet --set physics.enabled=false --set network.agents=24 --set network.delay=2 --set steps=30)
set(mpi "${MPIEXEC}" --oversubscribe --allow-run-as-root)
foreach(other "network.delay=3" "seed=8")
  string(MAKE_C_IDENTIFIER "${other}" dir)
  execute_process(COMMAND ${mpi} -np 1 "${VIPRO}" run ${scene} --out "${WORK}/${dir}"
      : -np 1 "${VIPRO}" run ${scene} --set ${other} --out "${WORK}/${dir}"
    RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 60)
  refused_once("rank 1 with --set ${other}" "${rc}" "${err}" "the MPI ranks loaded different scenes.*nothing was written"
    "the MPI ranks loaded different scenes" "${WORK}/${dir}")
endforeach()
# the same scene written two ways (a --set on one rank, the same value in hex on the other) is one
# scene: the ranks compare values, not text, and run it
execute_process(COMMAND ${mpi} -np 1 "${VIPRO}" run ${scene} --set seed=8 --out "${WORK}/same"
    : -np 1 "${VIPRO}" run ${scene} --set seed=0x8 --out "${WORK}/same"
  RESULT_VARIABLE rc ERROR_VARIABLE err TIMEOUT 60)
if(NOT rc EQUAL 0 OR NOT EXISTS "${WORK}/same/states.csv")
  message(FATAL_ERROR "seed=8 beside seed=0x8: exit ${rc}, expected 0 and a run\n${err}")
endif()
