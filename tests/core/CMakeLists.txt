saflip_add_test(NAME test_frames SOURCES test_frames.cpp LIBS saflip_core)
# emulator_slow: 10k-query brute-force comparisons, over 3 min each under qemu-aarch64.
saflip_add_test(NAME test_spatial_index SOURCES test_spatial_index.cpp LIBS saflip_core saflip_test_support
                LABELS "unit;property;emulator_slow")
saflip_add_test(NAME test_scan_deskew SOURCES test_scan_deskew.cpp LIBS saflip_core saflip_test_support)
