# A scene the split run does not do, over 2 MPI ranks: exit 2, the message on stderr (once, from
# rank 0), and no output folder.
include(${CMAKE_CURRENT_LIST_DIR}/../cli/common.cmake)
string(REPLACE "|" ";" args "${ARGS}")
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND "${MPIEXEC}" -np 2 --oversubscribe --allow-run-as-root "${VIPRO}" run ${args} --out "${WORK}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
refused_once("mpirun -np 2" "${rc}" "${err}" "cannot run over 2 MPI ranks: .*${REGEX}" "cannot run over 2 MPI ranks"
  "${WORK}")
