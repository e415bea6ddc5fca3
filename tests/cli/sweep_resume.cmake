# A sweep killed part-way and continued with --resume gives the same file as one run through,
# with no duplicate and no missing row. Two kills: a real SIGKILL during the run (wherever it
# lands), and a .partial file cut in the middle of a row.
string(REPLACE "|" ";" args "${ARGS}")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
execute_process(COMMAND "${VIPRO}" sweep ${args} --out "${WORK}/whole.csv" --quiet RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the uninterrupted sweep exited ${rc}")
endif()

# 1. SIGKILL after a moment, then resume
execute_process(COMMAND timeout -s KILL 0.3 "${VIPRO}" sweep ${args} --out "${WORK}/killed.csv" --quiet)
execute_process(COMMAND "${VIPRO}" sweep ${args} --out "${WORK}/killed.csv" --resume --quiet RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the resumed sweep exited ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${WORK}/whole.csv" "${WORK}/killed.csv" RESULT_VARIABLE diff)
if(NOT diff EQUAL 0)
  message(FATAL_ERROR "killed + resumed differs from the uninterrupted sweep")
endif()

# 2. a .partial cut in the middle of a row
file(READ "${WORK}/whole.csv" whole)
string(LENGTH "${whole}" n)
math(EXPR cut "${n} / 2 + 7")
string(SUBSTRING "${whole}" 0 ${cut} half)
file(WRITE "${WORK}/cut.csv.partial" "${half}")
execute_process(COMMAND "${VIPRO}" sweep ${args} --out "${WORK}/cut.csv" --resume --quiet RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "resuming a cut .partial exited ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${WORK}/whole.csv" "${WORK}/cut.csv" RESULT_VARIABLE diff)
if(NOT diff EQUAL 0)
  message(FATAL_ERROR "a cut .partial resumed differs from the uninterrupted sweep")
endif()
if(EXISTS "${WORK}/cut.csv.partial")
  message(FATAL_ERROR "the .partial file was not renamed when the sweep completed")
endif()
