# saflip_test_support: the allocation/page-fault guard and synthetic LiDAR-like scans, for tests
# and benchmarks. Never linked into flight code: the guard replaces malloc for the whole program.
saflip_add_library(NAME saflip_test_support
  SOURCES
    src/alloc_guard.cpp
    src/synthetic_scan.cpp
  DEPENDS saflip_core GTest::gtest)

saflip_add_test(NAME test_alloc_guard SOURCES test_alloc_guard.cpp LIBS saflip_test_support)
