# saflip_drivers_pcap: classic pcap (Ethernet/IPv4/UDP with fragment reassembly) and raw-payload
# readers over bytes in memory, plus a thin file loader. Used by golden tests, fuzzing and the
# host tool; pure parsing, no exceptions.
saflip_add_library(NAME saflip_drivers_pcap REALTIME NO_RTTI
  SOURCES
    src/pcap_reader.cpp
    src/pcap_file.cpp)
