saflip_add_test(NAME test_packet_lidar_source SOURCES test_packet_lidar_source.cpp
                LIBS saflip_drivers_lidar_source saflip_test_support)
