# saflip_sim_io: point-cloud files for host tools (saflip plan): PLY (ascii, binary little and big
# endian) and PCD (ascii, binary) with x, y, z fields. Hand-written, bounds-checked readers: see
# include/saflip/sim/point_cloud_io.hpp for why not Assimp or PCL.
saflip_add_library(NAME saflip_sim_io
  SOURCES
    src/point_cloud_io.cpp
    src/ply_reader.cpp
    src/pcd_reader.cpp
    src/scalar_field.cpp
  DEPENDS Eigen3::Eigen)
