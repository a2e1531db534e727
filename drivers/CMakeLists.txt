# Linux and device implementations of hal/ (DESIGN 2, 5). Each sub-folder is its own target
# (saflip_drivers_<name>) and depends on hal and core only; protocol codecs inside are pure.
saflip_add_subdirectories()
