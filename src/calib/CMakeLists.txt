# The arm calibration (thesis Ch. 2, Sec. 2.2): geometric and compliance models, identifiability,
# Levenberg-Marquardt estimation in Ceres, measurement campaigns and the calibrated arm files;
# observability and pose selection, the base frame by circle fits, ISO 9283 accuracy and
# repeatability.
find_package(Ceres REQUIRED)
mla_package_dependency(Ceres)
mla_add_module(NAME calib
  SOURCES model.cpp campaign.cpp identification.cpp simulate.cpp calibration_file.cpp figures.cpp
          observability.cpp pose_selection.cpp base_frame.cpp iso9283.cpp
  PARSERS calibration_file.cpp
  PUBLIC_DEPS mla::kin Eigen3::Eigen
  PRIVATE_DEPS mla::core mla::dyn mla::viz Ceres::ceres)
