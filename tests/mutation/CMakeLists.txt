# The mutation check (DESIGN 10): every slip in mutations.list, applied to a scratch copy of this
# tree (under the build folder), must make one of its covering tests fail. One ctest entry runs
# the whole list: it configures and builds the scratch copy once without sanitizers, then rebuilds
# only what each mutation touches. Label `mutation`; on 2 cores it takes minutes, not seconds.
# `python3 tests/mutation/run_mutations.py --help` runs it by hand (--only NAME for one entry).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME mutation.check
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_mutations.py
                   --source ${PROJECT_SOURCE_DIR} --work ${PROJECT_BINARY_DIR}/mutation
                   --compiler ${CMAKE_CXX_COMPILER} --shared-data ${SAFLIP_SHARED_DATA})
  # One processor: only its first build (about a minute of its 3-4) runs 2 jobs; then it rebuilds
  # one file and runs one test at a time, so reserving 2 would leave a core idle for minutes.
  # COST starts it first on a fresh machine (no cost data yet), so its length is not the tail.
  set_tests_properties(mutation.check PROPERTIES LABELS mutation TIMEOUT 1500 PROCESSORS 1 COST 400)
  # Cheap and always: every mutation's text is still in the code (a refactor names the entry).
  add_test(NAME mutation.texts_found
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_mutations.py
                   --source ${PROJECT_SOURCE_DIR} --work ${PROJECT_BINARY_DIR}/mutation --check-only)
  set_tests_properties(mutation.texts_found PROPERTIES LABELS unit TIMEOUT 60)
else()
  message(WARNING "python3 not found: the mutation check is not run (toolchain/install-deps.sh installs it)")
endif()
