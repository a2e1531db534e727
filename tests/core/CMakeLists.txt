saflip_add_test(NAME test_frames SOURCES test_frames.cpp LIBS saflip_core)
saflip_add_test(NAME test_spatial_index SOURCES test_spatial_index.cpp LIBS saflip_core saflip_test_support
                LABELS "unit;property")
saflip_add_test(NAME test_scan_deskew SOURCES test_scan_deskew.cpp LIBS saflip_core saflip_test_support)
