# Runs one scene of scenes/ (render off) and compares its states.csv with the SHA-256 that
# hashes.txt records for it, and its metrics.json with the golden file metrics/<scene>.json field
# by field (a changed or missing field fails and is named; a field the golden lacks is only
# reported, so adding a key to metrics.json does not touch every golden). A refactor must keep
# both (docs/design.md, "Regenerating what tests compare against"); an issue that changes outputs
# on purpose regenerates them with tools/regression-hashes.sh and says so.
# Inputs: VIPRO (the binary), SOURCE (the repository, the working directory), SCENE (relative to
# it), HASHES (the file), GOLDEN (the scene's golden metrics.json), WORK (a scratch folder).
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/json_diff.cmake)
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND "${VIPRO}" run "${SCENE}" --no-render --quiet --out "${WORK}"
  WORKING_DIRECTORY "${SOURCE}" RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0 AND NOT rc EQUAL 1)  # 1: the scene's expectation failed, which its hash shows too
  message(FATAL_ERROR "vipro run ${SCENE} exited ${rc}: ${err}")
endif()
file(STRINGS "${HASHES}" lines REGEX "^${SCENE} ")
list(LENGTH lines found)
if(NOT found EQUAL 1)
  message(FATAL_ERROR "${HASHES} has ${found} lines for ${SCENE}; regenerate it with tools/regression-hashes.sh")
endif()
string(REPLACE " " ";" fields "${lines}")
list(GET fields 1 want_states)
set(have_states "-")  # a scene with output.states = false writes none
if(EXISTS "${WORK}/states.csv")
  file(SHA256 "${WORK}/states.csv" have_states)
endif()
if(NOT have_states STREQUAL want_states)
  message(FATAL_ERROR "${SCENE}: states.csv changed (sha256 ${have_states}, expected ${want_states})")
endif()
if(NOT EXISTS "${GOLDEN}")
  message(FATAL_ERROR "${SCENE}: no golden metrics.json at ${GOLDEN}; regenerate with tools/regression-hashes.sh")
endif()
file(READ "${WORK}/metrics.json" have_metrics)
file(READ "${GOLDEN}" want_metrics)
set(changed "")
set(added "")
json_diff("${have_metrics}" "${want_metrics}" "" changed added)
if(added)
  list(JOIN added ", " added_text)
  message(STATUS "${SCENE}: metrics.json has fields its golden lacks (regenerate to hold them): ${added_text}")
endif()
if(changed)
  list(JOIN changed "\n  " changed_text)
  message(FATAL_ERROR "${SCENE}: metrics.json differs from ${GOLDEN}:\n  ${changed_text}")
endif()
# the manifest (docs/outputs.md) lists exactly the files the run wrote; it is not hashed, being a
# list of names, not an output of the simulation
if(NOT EXISTS "${WORK}/.vipro-manifest")
  message(FATAL_ERROR "${SCENE}: the run wrote no .vipro-manifest")
endif()
file(STRINGS "${WORK}/.vipro-manifest" listed REGEX "^f ")
list(TRANSFORM listed REPLACE "^f " "")
file(GLOB_RECURSE written RELATIVE "${WORK}" LIST_DIRECTORIES false "${WORK}/*")
list(REMOVE_ITEM written ".vipro-manifest")
list(SORT listed)
list(SORT written)
if(NOT listed STREQUAL written)
  message(FATAL_ERROR "${SCENE}: .vipro-manifest lists '${listed}', the run wrote '${written}'")
endif()
file(REMOVE_RECURSE "${WORK}")
