# output_limit_gib's estimate must not fall below what a run writes: runs SCENE (ARGS, no frames)
# into WORK/run, sums the bytes of its files, and requires a second run, whose output_limit_gib
# is that total (rounded down), to be refused with exit 2 and nothing written. A per-row estimate
# that undercounts (robots.csv was counted at 200 B a row; rows of 200-231 B were written) lets a
# run write more than the limit its user set.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
string(REPLACE "|" ";" args "${ARGS}")
file(REMOVE_RECURSE "${WORK}")
run_vipro("the run" "${VIPRO}" run "${SCENE}" ${args} --no-render --quiet --out "${WORK}/run")
file(GLOB_RECURSE written "${WORK}/run/*")
set(total 0)
foreach(f IN LISTS written)
  file(SIZE "${f}" size)
  math(EXPR total "${total} + ${size}")
endforeach()
# the total in GiB with nine decimals, rounded down (cmake's math is integer)
math(EXPR nano "${total} * 1000000000 / 1073741824")
math(EXPR whole "${nano} / 1000000000")
math(EXPR frac "${nano} % 1000000000 + 1000000000")
string(SUBSTRING "${frac}" 1 9 frac)
set(limit "${whole}.${frac}")
execute_process(COMMAND "${VIPRO}" run "${SCENE}" ${args} --no-render --quiet --out "${WORK}/limited"
  --set output_limit_gib=${limit} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "above output_limit_gib")
  message(FATAL_ERROR "the run wrote ${total} B; with output_limit_gib = ${limit} it exited ${rc}, expected 2 (refused):\n${err}")
endif()
if(EXISTS "${WORK}/limited")
  message(FATAL_ERROR "the refused run wrote ${WORK}/limited")
endif()
