# A sweep killed part-way and continued with --resume gives the same file as one run through,
# with no duplicate and no missing row. Two kills: a real SIGKILL during the run (wherever it
# lands), and a .partial file cut in the middle of a row.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
string(REPLACE "|" ";" args "${ARGS}")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
run_vipro("the uninterrupted sweep" "${VIPRO}" sweep ${args} --out "${WORK}/whole.csv" --quiet)

# 1. SIGKILL after a moment, then resume
execute_process(COMMAND timeout -s KILL 0.3 "${VIPRO}" sweep ${args} --out "${WORK}/killed.csv" --quiet)
run_vipro("the resumed sweep" "${VIPRO}" sweep ${args} --out "${WORK}/killed.csv" --resume --quiet)
same_file("${WORK}/whole.csv" "${WORK}/killed.csv" "killed and resumed")

# 2. a .partial cut in the middle of a row
cut_copy("${WORK}/whole.csv" "${WORK}/cut.csv.partial" 2 7)
run_vipro("resuming a cut .partial" "${VIPRO}" sweep ${args} --out "${WORK}/cut.csv" --resume --quiet)
same_file("${WORK}/whole.csv" "${WORK}/cut.csv" "a cut .partial, resumed")
if(EXISTS "${WORK}/cut.csv.partial")
  message(FATAL_ERROR "the .partial file was not renamed when the sweep completed")
endif()
