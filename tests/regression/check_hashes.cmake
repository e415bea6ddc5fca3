# Runs one scene of scenes/ (render off) and compares the SHA-256 of states.csv and metrics.json
# with the line of hashes.txt that names it. A refactor must keep every line (docs/design.md,
# "Regenerating what tests compare against"); an issue that changes outputs on purpose regenerates the file with
# tools/regression-hashes.sh and says so.
# Inputs: VIPRO (the binary), SOURCE (the repository, the working directory), SCENE (relative to
# it), HASHES (the file), WORK (a scratch folder).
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
list(GET fields 2 want_metrics)
set(have_states "-")  # a scene with output.states = false writes none
if(EXISTS "${WORK}/states.csv")
  file(SHA256 "${WORK}/states.csv" have_states)
endif()
file(SHA256 "${WORK}/metrics.json" have_metrics)
if(NOT have_states STREQUAL want_states)
  message(FATAL_ERROR "${SCENE}: states.csv changed (sha256 ${have_states}, expected ${want_states})")
endif()
if(NOT have_metrics STREQUAL want_metrics)
  message(FATAL_ERROR "${SCENE}: metrics.json changed (sha256 ${have_metrics}, expected ${want_metrics})")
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
