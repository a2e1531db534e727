# The code passes its own .clang-format: checked on every source and header, so style never
# drifts between the people who touch a file.
find_program(SAFLIP_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(SAFLIP_CLANG_FORMAT)
  add_test(NAME lint.clang_format
           COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${SAFLIP_CLANG_FORMAT} -DROOT=${PROJECT_SOURCE_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/clang_format_check.cmake)
  set_tests_properties(lint.clang_format PROPERTIES LABELS unit TIMEOUT 300)
else()
  message(WARNING "clang-format not found: the format check is not run (toolchain/install-deps.sh installs it)")
endif()

# The code passes its own .clang-tidy (bugprone, performance and a few others, warnings as errors):
# clang-tidy over the project's translation units in compile_commands.json. It takes minutes, so a
# build asks for it with SAFLIP_CLANG_TIDY; SAFLIP_CLANG_TIDY_DIRS picks the top-level folders
# whose sources it checks. With 2 jobs the whole tree takes 9-12 minutes and core, hal, drivers and
# rt_loop about 2.5, so the ci preset checks those four (the flight code) and keeps CI short.
option(SAFLIP_CLANG_TIDY "Add the lint.clang_tidy test (clang-tidy over the project's sources)" OFF)
set(SAFLIP_CLANG_TIDY_DIRS "core;hal;drivers;rt_loop;sim;tests;bench"
    CACHE STRING "Top-level folders whose sources lint.clang_tidy checks")
if(SAFLIP_CLANG_TIDY)
  find_program(SAFLIP_CLANG_TIDY_EXE NAMES clang-tidy-14 clang-tidy)
  find_program(SAFLIP_RUN_CLANG_TIDY NAMES run-clang-tidy-14 run-clang-tidy)
  if(NOT CMAKE_EXPORT_COMPILE_COMMANDS)
    message(WARNING "CMAKE_EXPORT_COMPILE_COMMANDS is off: the clang-tidy check is not run")
  elseif(NOT SAFLIP_CLANG_TIDY_EXE OR NOT SAFLIP_RUN_CLANG_TIDY)
    message(WARNING "clang-tidy not found: the clang-tidy check is not run (toolchain/install-deps.sh installs it)")
  else()
    add_test(NAME lint.clang_tidy
             COMMAND ${CMAKE_COMMAND} -DRUN_CLANG_TIDY=${SAFLIP_RUN_CLANG_TIDY} -DCLANG_TIDY=${SAFLIP_CLANG_TIDY_EXE}
                     -DROOT=${PROJECT_SOURCE_DIR} -DBUILD=${PROJECT_BINARY_DIR} "-DDIRS=${SAFLIP_CLANG_TIDY_DIRS}"
                     -DJOBS=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/clang_tidy_check.cmake)
    # Two clang-tidy processes: ctest counts both against its -j, so nothing else runs beside them.
    # COST: started first on a fresh machine (no cost data), where nothing else can fill its tail.
    set_tests_properties(lint.clang_tidy PROPERTIES LABELS lint TIMEOUT 2400 PROCESSORS 2 COST 300)
  endif()
endif()

# Every flight target is built without exceptions (REALTIME), RTTI or not: checked on the build's
# own compile commands, so a new folder under core, drivers or rt_loop cannot forget it. The
# folders listed here hold the start-up and non-real-time code allowed to throw.
# rt_loop/fw is saflip-fw's start-up and wiring (main, its configuration loader on yaml-cpp) and
# the writers its non-real-time drainer runs (captures.csv); what runs on the real-time thread is
# in the REALTIME targets it wires (rt_loop/app, cycle, executive, drivers).
set(SAFLIP_EXCEPTIONS_ALLOWED_DIRS "rt_loop/config;rt_loop/camera;rt_loop/log;rt_loop/fw"
    CACHE STRING "Folders of flight code allowed to use exceptions (start-up loaders, the log)")
if(CMAKE_EXPORT_COMPILE_COMMANDS)
  add_test(NAME lint.flight_code_without_exceptions
           COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DBUILD=${PROJECT_BINARY_DIR}
                   "-DALLOWED=${SAFLIP_EXCEPTIONS_ALLOWED_DIRS}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/flight_no_exceptions_check.cmake)
  set_tests_properties(lint.flight_code_without_exceptions PROPERTIES LABELS unit TIMEOUT 120)
endif()
