# Helpers that give every saflip target the same warnings, sanitizers and naming.

set(SAFLIP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wformat=2
    -Wimplicit-fallthrough)

function(saflip_target_defaults target)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    return()
  endif()
  target_compile_options(${target} PRIVATE ${SAFLIP_WARNINGS})
  if(SAFLIP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(SAFLIP_SANITIZE)
    # No vptr check: the NO_RTTI targets (below) have no type information for UBSan's vptr check
    # in the code that calls into them to check against.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-sanitize=vptr
                                             -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined -fno-sanitize=vptr)
  endif()
endfunction()

# saflip_add_library(NAME <target> [REALTIME] [NO_RTTI] SOURCES ... [DEPENDS ...] [PRIVATE_DEPENDS ...])
# REALTIME marks flight code, which must never throw: it is compiled without exceptions (DESIGN 2),
#   so a `throw` or `try` in it does not compile, and the standard library's would-be throws
#   (bad_alloc, out_of_range) end the program. Every flight target is REALTIME, polymorphic or not.
# NO_RTTI also leaves out type information (no dynamic_cast or typeid), for targets that define
#   no polymorphic class of their own (the pure codecs). Not for a target whose classes implement
#   a hal interface or are derived from elsewhere: code built with RTTI (tests, tools) that derives
#   from, or dynamic_casts to, such a class needs its typeinfo, which -fno-rtti does not emit.
#   Kept apart from REALTIME so that no-RTTI never forces exceptions back on.
function(saflip_add_library)
  cmake_parse_arguments(ARG "REALTIME;NO_RTTI;INTERFACE" "NAME" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  if(ARG_INTERFACE)
    add_library(${ARG_NAME} INTERFACE)
    target_include_directories(${ARG_NAME} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${ARG_NAME} INTERFACE ${ARG_DEPENDS})
  else()
    add_library(${ARG_NAME} STATIC ${ARG_SOURCES})
    target_include_directories(${ARG_NAME} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${ARG_NAME} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
    saflip_target_defaults(${ARG_NAME})
    if(ARG_REALTIME)
      target_compile_options(${ARG_NAME} PRIVATE -fno-exceptions)
    endif()
    if(ARG_NO_RTTI)
      target_compile_options(${ARG_NAME} PRIVATE -fno-rtti)
    endif()
  endif()
  add_library(saflip::${ARG_NAME} ALIAS ${ARG_NAME})
endfunction()

# saflip_add_executable(NAME <target> SOURCES ... [DEPENDS ...])
function(saflip_add_executable)
  cmake_parse_arguments(ARG "" "NAME;OUTPUT_NAME" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPENDS})
  if(ARG_OUTPUT_NAME)
    set_target_properties(${ARG_NAME} PROPERTIES OUTPUT_NAME ${ARG_OUTPUT_NAME})
  endif()
  saflip_target_defaults(${ARG_NAME})
endfunction()

# saflip_add_test(NAME <test> SOURCES ... [LIBS ...] [LABELS ...] [TIMEOUT s])
# One GoogleTest executable per call; every TEST in it becomes its own ctest entry so a failure
# names the behaviour, not the file. Tests find ../shared/data through SAFLIP_SHARED_DATA.
set(SAFLIP_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real sensor data shared beside the checkout")
# In a flight-only build (SAFLIP_FLIGHT_ONLY) a test that links a saflip library which is not
# built there (a host tool's) is left out, with a status line saying so.
function(saflip_add_test)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(SAFLIP_FLIGHT_ONLY)
    foreach(lib ${ARG_LIBS})
      if(lib MATCHES "^saflip_" AND NOT TARGET ${lib})
        message(STATUS "${ARG_NAME}: not in this flight-only build (links ${lib})")
        return()
      endif()
    endforeach()
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${ARG_NAME} PRIVATE SAFLIP_SHARED_DATA="${SAFLIP_SHARED_DATA}"
                                                 SAFLIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  saflip_target_defaults(${ARG_NAME})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  include(GoogleTest)
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  # Labels are set by a file ctest includes after the discovered tests: gtest_discover_tests
  # hands PROPERTIES on as one flat list, so a list of labels ("unit;needs_host_kernel") would
  # split and every label but the first would be lost (and with it the presets' label filters).
  set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME}_labels.cmake)
  file(WRITE ${labels_file}
       "if(${ARG_NAME}_TESTS)\n  set_tests_properties(\${${ARG_NAME}_TESTS} PROPERTIES LABELS \"${ARG_LABELS}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
endfunction()

# Adds every immediate sub-folder that has a CMakeLists.txt, in name order, so that parallel work
# on separate sub-folders never edits the same parent file. Sub-folders named in
# SAFLIP_SKIP_SUBDIRECTORIES are left out.
function(saflip_add_subdirectories)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child ${children})
    if(child IN_LIST SAFLIP_SKIP_SUBDIRECTORIES)
      continue()
    endif()
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()
