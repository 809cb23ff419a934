find_package(yaml-cpp REQUIRED)
mla_package_dependency(yaml-cpp)
mla_add_module(NAME core SOURCES parse.cpp files.cpp yaml_reader.cpp
  PARSERS parse.cpp files.cpp yaml_reader.cpp PUBLIC_DEPS yaml-cpp)
