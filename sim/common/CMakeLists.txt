# saflip_sim_common: header-only helpers shared by the simulator's libraries (seeded random
# numbers that are identical on every standard library). Host code only.
saflip_add_library(NAME saflip_sim_common INTERFACE DEPENDS Eigen3::Eigen)
