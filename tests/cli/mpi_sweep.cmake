# The same sweep in one process and over 2 MPI ranks (on this one machine) writes the same CSV;
# and a cut .partial resumes under MPI to the same file.
include(${CMAKE_CURRENT_LIST_DIR}/common.cmake)
string(REPLACE "|" ";" args "${ARGS}")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(mpi "${MPIEXEC}" -np 2 --oversubscribe --allow-run-as-root)
run_vipro("the single-process sweep" "${VIPRO}" sweep ${args} --out "${WORK}/one.csv" --quiet)
run_vipro("mpirun -np 2" ${mpi} "${VIPRO}" sweep ${args} --jobs 1 --out "${WORK}/two.csv" --quiet)
same_file("${WORK}/one.csv" "${WORK}/two.csv" "the 2-rank sweep")
cut_copy("${WORK}/one.csv" "${WORK}/resumed.csv.partial" 3 5)
file(COPY_FILE "${WORK}/one.csv.fingerprint" "${WORK}/resumed.csv.partial.fingerprint")  # the same sweep
run_vipro("the resumed 2-rank sweep" ${mpi} "${VIPRO}" sweep ${args} --jobs 1 --resume --out "${WORK}/resumed.csv" --quiet)
same_file("${WORK}/one.csv" "${WORK}/resumed.csv" "the resumed 2-rank sweep")
