# Host tools (DESIGN 2, 7): the `saflip` command. Heavier libraries are allowed here; the
# firmware never links this folder.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Simulator libraries (DESIGN 7), one target per sub-folder.
add_subdirectory(common)
add_subdirectory(world)
add_subdirectory(scoring)
add_subdirectory(log)
add_subdirectory(vehicle)

# The host tool `saflip`. Each sub-command lives in its own tool/cmd_<name>.cpp and registers in
# tool/main.cpp; add its source and libraries below.
saflip_add_executable(NAME saflip_cli OUTPUT_NAME saflip
  SOURCES tool/main.cpp
  DEPENDS CLI11::CLI11)
set_target_properties(saflip_cli PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
