# The PLC link over Modbus TCP (libmodbus, found with pkg-config).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)
mla_add_module(NAME plc SOURCES registers.cpp client.cpp server.cpp PARSERS registers.cpp
  PUBLIC_DEPS mla::core
  PRIVATE_DEPS $<BUILD_INTERFACE:PkgConfig::MODBUS>)
# The static library needs libmodbus at the consumer's link: by name in the installed package
# (the pkg-config imported target exists only in this build).
target_link_libraries(mla_plc INTERFACE $<INSTALL_INTERFACE:modbus>)
