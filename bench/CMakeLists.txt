# saflip_bench: Google Benchmark suite (DESIGN 9). Every case runs its baseline beside saflip in the
# same process, so ratios hold on a noisy machine. `--benchmark_format=json` for machine output.
find_package(benchmark REQUIRED)

saflip_add_executable(NAME saflip_bench
  SOURCES
    index_bench.cpp
  DEPENDS saflip_core saflip_test_support benchmark::benchmark)
set_target_properties(saflip_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# Further benchmark sources are added by their owners, one line each:
# target_sources(saflip_bench PRIVATE <file>.cpp)
