# A sweep over seeds of a scene whose random starts put a robot inside an obstacle for some seeds
# (the obstacles example: seed 5 does, seed 4 does not). The refused seed is a row with verdict
# "refused" and the loader's message in `error`, the sweep exits 0, says how many were refused,
# and its summary counts them; with robots.start = "free" no seed is refused, and seed 4, whose
# starts fit, gives the same row; a sweep of refused seeds only exits 2 and writes nothing.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(tiny --set steps=5 --with-physics --jobs 2)

execute_process(COMMAND "${VIPRO}" sweep "${SCENE}" --vary seed=4:5 ${tiny} --out "${WORK}/drawn.csv"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "a sweep with a refused seed exited ${rc}, expected 0\n${err}")
endif()
if(NOT err MATCHES "warning: 1 of 2 runs were refused \\(verdict \"refused\"")
  message(FATAL_ERROR "the sweep did not say a run was refused:\n${err}")
endif()
file(STRINGS "${WORK}/drawn.csv" rows)
list(GET rows 0 header)
list(GET rows 1 four)
list(GET rows 2 five)
if(NOT header MATCHES ",verdict,error,")
  message(FATAL_ERROR "no error column after verdict: ${header}")
endif()
if(NOT five MATCHES "^1,5,,,,,,,,,,,,refused,\".*obstacles.toml:[0-9]+:[0-9]+: robot [0-9]+ starts at .* a robot cannot start inside an obstacle")
  message(FATAL_ERROR "seed 5's row is not a refused one with the loader's message: ${five}")
endif()
if(four MATCHES "refused")
  message(FATAL_ERROR "seed 4 was refused: ${four}")
endif()
file(STRINGS "${WORK}/drawn.summary.csv" summary)
list(GET summary 0 sheader)
list(GET summary 1 srow)
if(NOT sheader MATCHES "^runs,refused," OR NOT srow MATCHES "^1,1,")
  message(FATAL_ERROR "the summary does not count 1 run and 1 refused:\n${sheader}\n${srow}")
endif()

run_vipro("the sweep with free starts" "${VIPRO}" sweep "${SCENE}" --vary seed=4:5 ${tiny} --set robots.start=free
  --out "${WORK}/free.csv" --quiet)
file(STRINGS "${WORK}/free.csv" free_rows)
list(GET free_rows 1 free_four)
list(GET free_rows 2 free_five)
if(free_five MATCHES "refused" OR NOT free_four STREQUAL four)
  message(FATAL_ERROR "free starts: seed 5 refused, or seed 4 (whose starts fit) moved:\n${four}\n${free_four}\n${free_five}")
endif()

execute_process(COMMAND "${VIPRO}" sweep "${SCENE}" --vary seed=5,5 ${tiny} --out "${WORK}/none/s.csv"
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "a robot cannot start inside an obstacle" OR EXISTS "${WORK}/none")
  message(FATAL_ERROR "a sweep of refused runs only: exit ${rc} (expected 2, nothing written)\n${err}")
endif()
