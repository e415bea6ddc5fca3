# vipro plot draws every column of a tiny physics sweep (two delays, four seeds of the obstacles
# example, one of them refused): numbers as medians with bands, true/false as fractions, the
# words of verdict and physical_verdict as a fraction per word. Each column's figure must exist.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
run_vipro("the sweep" "${VIPRO}" sweep "${SCENE}" --vary network.delay=0,10 --vary seed=3:6 --set steps=20
  --with-physics --jobs 2 --out "${WORK}/s.csv" --quiet)
file(STRINGS "${WORK}/s.csv" rows LIMIT_COUNT 1)
string(REPLACE "," ";" columns "${rows}")
list(REMOVE_ITEM columns run network.delay seed)
list(LENGTH columns n)
if(n LESS 20)
  message(FATAL_ERROR "only ${n} columns in the sweep: ${rows}")
endif()
foreach(c IN LISTS columns)
  execute_process(COMMAND "${VIPRO}" plot "${WORK}/s.csv" --x network.delay --y ${c} --format svg --out "${WORK}/${c}"
    RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
  if(NOT rc EQUAL 0 OR NOT EXISTS "${WORK}/${c}.svg")
    message(FATAL_ERROR "vipro plot --y ${c} exited ${rc}\n${err}")
  endif()
endforeach()
