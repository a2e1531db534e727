# rt_loop (DESIGN 6): the fixed-rate executive and saflip-fw, and the loaders of the files people
# write (config/). Each sub-folder with a CMakeLists.txt is one target.
saflip_add_subdirectories()
