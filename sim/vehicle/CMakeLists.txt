# saflip_sim_vehicle: the simulated multirotor and its autopilot (DESIGN 7) - reference tracking
# with speed/acceleration/yaw-rate limits, seeded wind gusts, noisy pose estimate.
saflip_add_library(NAME saflip_sim_vehicle
  SOURCES src/multirotor.cpp
  DEPENDS saflip_core saflip_sim_common)
