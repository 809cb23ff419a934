# The arm dynamics: recursive Newton-Euler on the moving deck, the thesis' split of the joint
# torques, the free joints' forward dynamics, and the arms' multibody models.
mla_add_module(NAME dyn SOURCES multibody.cpp arms.cpp PARSERS arms.cpp
  PUBLIC_DEPS mla::kin mla::sea Eigen3::Eigen)
