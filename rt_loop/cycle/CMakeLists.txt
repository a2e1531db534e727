# saflip_rt_cycle: one cycle of the flight software over HAL interfaces only (DESIGN 6). The
# firmware's fixed-rate executive and the simulator run this same code.
saflip_add_library(NAME saflip_rt_cycle REALTIME
  SOURCES src/flight_cycle.cpp
  DEPENDS saflip_core saflip_hal saflip_rt_telemetry)
