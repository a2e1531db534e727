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
  # The build inside uses 2 jobs: ctest counts them, so at most one other test runs beside it.
  set_tests_properties(mutation.check PROPERTIES LABELS mutation TIMEOUT 1500 PROCESSORS 2)
  # Cheap and always: every mutation's text is still in the code (a refactor names the entry).
  add_test(NAME mutation.texts_found
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_mutations.py
                   --source ${PROJECT_SOURCE_DIR} --work ${PROJECT_BINARY_DIR}/mutation --check-only)
  set_tests_properties(mutation.texts_found PROPERTIES LABELS unit TIMEOUT 60)
else()
  message(WARNING "python3 not found: the mutation check is not run (toolchain/install-deps.sh installs it)")
endif()
