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
file(COPY_FILE "${WORK}/whole.csv.fingerprint" "${WORK}/cut.csv.partial.fingerprint")  # the same sweep
run_vipro("resuming a cut .partial" "${VIPRO}" sweep ${args} --out "${WORK}/cut.csv" --resume --quiet)
same_file("${WORK}/whole.csv" "${WORK}/cut.csv" "a cut .partial, resumed")
if(EXISTS "${WORK}/cut.csv.partial" OR EXISTS "${WORK}/cut.csv.partial.fingerprint")
  message(FATAL_ERROR "the .partial file or its fingerprint was not renamed when the sweep completed")
endif()

# 3. a resume of another sweep is refused, saying what differs, and touches nothing
cut_copy("${WORK}/whole.csv" "${WORK}/other.csv.partial" 2 7)
file(COPY_FILE "${WORK}/whole.csv.fingerprint" "${WORK}/other.csv.partial.fingerprint")
file(SHA256 "${WORK}/other.csv.partial" before)
execute_process(COMMAND "${VIPRO}" sweep ${args} --set gain.min=0.03 --out "${WORK}/other.csv" --resume --quiet
  RESULT_VARIABLE rc ERROR_VARIABLE err)
file(SHA256 "${WORK}/other.csv.partial" after)
if(NOT rc EQUAL 2 OR NOT err MATCHES "not the sweep in .*'set gain.min=0.03. now was not there before")
  message(FATAL_ERROR "a resume with another --set: exit ${rc}, ${err}")
endif()
if(NOT before STREQUAL after OR EXISTS "${WORK}/other.csv")
  message(FATAL_ERROR "a refused resume changed the partial file or wrote the CSV")
endif()
