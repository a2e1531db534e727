# Fails when clang-tidy, with the root .clang-tidy (warnings as errors), reports anything in the
# project's translation units listed in compile_commands.json. DIRS names the top-level folders
# whose sources are checked; their headers are checked through HeaderFilterRegex. Sources
# generated into the build tree (sim/run's demo_mission.cpp: a string literal around the demo
# mission) are not: clang-tidy finds .clang-tidy beside the sources, not in a build tree.
# Inputs: RUN_CLANG_TIDY, CLANG_TIDY, ROOT (source dir), BUILD (dir of compile_commands.json),
# DIRS (;-list), JOBS.
set(db_file ${BUILD}/compile_commands.json)
if(NOT EXISTS ${db_file})
  message(FATAL_ERROR "clang-tidy: ${db_file} does not exist (configure with CMAKE_EXPORT_COMPILE_COMMANDS=ON)")
endif()

# Python regex for the sources to check: <ROOT>/<one of DIRS>/...
function(regex_escape out text)
  string(REGEX REPLACE "([][.*+?^$(){}|\\\\])" "\\\\\\1" escaped "${text}")
  set(${out} "${escaped}" PARENT_SCOPE)
endfunction()
regex_escape(root_re "${ROOT}")
regex_escape(tidy_re "${CLANG_TIDY}")
list(JOIN DIRS "|" dirs_re)
set(file_re "^${root_re}/(${dirs_re})/")

# Count what the regex selects, so a wrong path can never make the check pass on nothing.
file(READ ${db_file} db)
string(JSON entries LENGTH "${db}")
set(files)
if(entries GREATER 0)
  math(EXPR last "${entries} - 1")
  foreach(i RANGE ${last})
    string(JSON f GET "${db}" ${i} file)
    if(f MATCHES "${file_re}")
      list(APPEND files ${f})
    endif()
  endforeach()
endif()
list(REMOVE_DUPLICATES files)
list(LENGTH files n)
if(n EQUAL 0)
  message(FATAL_ERROR "clang-tidy: no translation unit of ${DIRS} in ${db_file}")
endif()

execute_process(COMMAND ${RUN_CLANG_TIDY} -clang-tidy-binary=${CLANG_TIDY} -p=${BUILD} -j=${JOBS} -quiet
                        ${file_re}
                WORKING_DIRECTORY ${BUILD} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  # Keep the findings; drop run-clang-tidy's colours, its echo of every command line and
  # clang's counts.
  string(ASCII 27 esc)
  string(REGEX REPLACE "${esc}\\[[0-9;]*m" "" out "${out}")
  string(REGEX REPLACE "(^|\n)${tidy_re} [^\n]*" "" out "${out}")
  string(REGEX REPLACE "[0-9]+ warnings? (and [0-9]+ errors? )?generated\\.\n" "" err "${err}")
  message(NOTICE "${out}\n${err}")  # verbatim: FATAL_ERROR would re-wrap the source excerpts
  message(FATAL_ERROR "clang-tidy: findings in ${DIRS} (above; fix them, see .clang-tidy)")
endif()
message(STATUS "clang-tidy: ${n} translation units of ${DIRS} clean")
