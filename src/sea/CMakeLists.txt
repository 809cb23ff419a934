find_package(FFTW3 REQUIRED)
mla_package_dependency(FFTW3)
find_package(Threads REQUIRED)
mla_package_dependency(Threads)
find_package(nlohmann_json 3 REQUIRED)
mla_package_dependency(nlohmann_json)
mla_add_module(NAME sea
  SOURCES pose.cpp spectrum.cpp directional.cpp wamit.cpp vessel.cpp scene.cpp synthesis.cpp
          spectral_analysis.cpp scene_metadata.cpp vessel_file.cpp
  PARSERS wamit.cpp scene_metadata.cpp vessel_file.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS mla::core FFTW3::fftw3 Threads::Threads nlohmann_json::nlohmann_json)
