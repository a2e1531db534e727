# saflip_hal: interfaces and plain data types between core and the world (DESIGN 2). Header-only;
# depends on nothing but core's plain types. One header per interface under include/saflip/hal/.
saflip_add_library(NAME saflip_hal INTERFACE DEPENDS saflip_core)
