# One scene in one process and over each of RANKS MPI ranks (on this one machine): states.csv (and
# network.csv where one process writes it) is byte-identical, and metrics.json is too once its last
# member, "distributed" (the halo traffic, which only a split run has), is taken out.
include(${CMAKE_CURRENT_LIST_DIR}/../cli/common.cmake)
string(REPLACE "|" ";" args "${ARGS}")
string(REPLACE "|" ";" ranks "${RANKS}")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
run_vipro("the single process" "${VIPRO}" run ${args} --no-render --quiet --out "${WORK}/one")
file(READ "${WORK}/one/metrics.json" single)
foreach(r ${ranks})
  run_vipro("mpirun -np ${r}" "${MPIEXEC}" -np ${r} --oversubscribe --allow-run-as-root
    "${VIPRO}" run ${args} --no-render --quiet --out "${WORK}/r${r}")
  same_file("${WORK}/one/states.csv" "${WORK}/r${r}/states.csv" "states.csv over ${r} ranks")
  if(EXISTS "${WORK}/one/network.csv")  # a disk's connectivity, measured on rank 0
    same_file("${WORK}/one/network.csv" "${WORK}/r${r}/network.csv" "network.csv over ${r} ranks")
  endif()
  file(READ "${WORK}/r${r}/metrics.json" split)
  string(FIND "${split}" ",\n  \"distributed\": {" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "metrics.json over ${r} ranks has no \"distributed\" member")
  endif()
  string(REGEX MATCH "\"ranks\": ([0-9]+)" _ "${split}")
  if(NOT CMAKE_MATCH_1 EQUAL r)
    message(FATAL_ERROR "metrics.json over ${r} ranks says ranks ${CMAKE_MATCH_1}")
  endif()
  string(FIND "${split}" "\"partition\": \"${PARTITION}\"" said)  # as written: "index (rcm not narrower)" has parentheses
  if(PARTITION AND said EQUAL -1)
    message(FATAL_ERROR "metrics.json over ${r} ranks does not say the blocks were cut along the ${PARTITION} order")
  endif()
  string(SUBSTRING "${split}" 0 ${at} head)
  if(NOT "${head}\n}\n" STREQUAL "${single}")
    file(WRITE "${WORK}/r${r}/metrics-without-distributed.json" "${head}\n}\n")
    message(FATAL_ERROR "metrics.json over ${r} ranks differs from the single process's "
      "(${WORK}/r${r}/metrics-without-distributed.json against ${WORK}/one/metrics.json)")
  endif()
endforeach()
