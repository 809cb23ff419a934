find_package(nlohmann_json 3 REQUIRED)
mla_package_dependency(nlohmann_json)
mla_add_module(NAME predict
  SOURCES series.cpp predictor.cpp training.cpp floor.cpp model_file.cpp evaluation.cpp
          kernels.cpp campaign.cpp
  PARSERS series.cpp model_file.cpp
  PUBLIC_DEPS mla::sea Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS mla::core mla::viz)
