mla_add_module(NAME otg SOURCES types.cpp trajectory.cpp generator.cpp online.cpp
  filtered.cpp discrete_fir.cpp batch_csv.cpp PARSERS batch_csv.cpp PRIVATE_DEPS mla::core)
