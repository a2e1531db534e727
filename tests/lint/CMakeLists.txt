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
