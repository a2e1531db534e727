# saflip_sim_common: header-only helpers shared by the simulator's libraries (seeded random
# numbers that are identical on every standard library, a worker pool). Host code only.
find_package(Threads REQUIRED)
saflip_add_library(NAME saflip_sim_common INTERFACE DEPENDS Eigen3::Eigen Threads::Threads)
