mla_add_module(NAME sensorlink
  SOURCES geocom.cpp nmea.cpp transport.cpp total_station.cpp imu.cpp
  PARSERS geocom.cpp nmea.cpp transport.cpp
  PUBLIC_DEPS mla::core)
