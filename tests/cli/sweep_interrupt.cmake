# SIGINT during a sweep: exit 130, the finished rows flushed to the .partial, and --resume
# completes the same file as an uninterrupted sweep.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
string(REPLACE "|" ";" args "${ARGS}")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
run_vipro("the uninterrupted sweep" "${VIPRO}" sweep ${args} --out "${WORK}/whole.csv" --quiet)
execute_process(COMMAND timeout --preserve-status -s INT 0.4 "${VIPRO}" sweep ${args} --out "${WORK}/int.csv" --quiet
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 AND EXISTS "${WORK}/int.csv")
  message(STATUS "the sweep finished before the signal: nothing to resume")
elseif(NOT rc EQUAL 130)
  message(FATAL_ERROR "an interrupted sweep exited ${rc}, expected 130\n${err}")
elseif(err STREQUAL "")
  # the signal came before vipro set its handler (during start-up): killed by the default action
  message(STATUS "interrupted during start-up")
elseif(NOT err MATCHES "interrupted: [0-9]+ of [0-9]+ runs are in .*--resume continues")
  message(FATAL_ERROR "no interruption message: ${err}")
endif()
run_vipro("the resumed sweep" "${VIPRO}" sweep ${args} --out "${WORK}/int.csv" --resume --quiet)
same_file("${WORK}/whole.csv" "${WORK}/int.csv" "interrupted and resumed")
