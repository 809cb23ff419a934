# The deployment: the controller as a real-time process on the PLC's Modbus TCP link and the
# sensors' links, and the PLC/arm simulator behind the same interfaces.
if(NOT TARGET mla::sim OR NOT TARGET mla::plc OR NOT TARGET mla::sensorlink OR NOT TARGET mla::hmi)
  message(FATAL_ERROR "the deploy module needs the sim, plc, sensorlink and hmi modules (MLA_ENABLE_MODULES)")
endif()
mla_add_module(NAME deploy
  SOURCES cycle_clock.cpp controller_config.cpp plc_mapping.cpp controller_process.cpp
          plant_server.cpp
  PARSERS controller_config.cpp
  PUBLIC_DEPS mla::sim mla::plc
  PRIVATE_DEPS mla::core mla::sensorlink mla::hmi)
