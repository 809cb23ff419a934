# The hydraulic joints of the loading arms (plant, load from the arm dynamics), the thesis'
# joint controllers, and the thesis' joint experiments analysed with the identification tools.
if(NOT TARGET mla::ident OR NOT TARGET mla::dyn)
  message(FATAL_ERROR "the joint module needs the ident and dyn modules (MLA_ENABLE_MODULES)")
endif()
mla_add_module(NAME joint
  SOURCES plant.cpp load.cpp controller.cpp experiments.cpp
  PUBLIC_DEPS mla::ident mla::dyn mla::kin mla::core Eigen3::Eigen
  PRIVATE_DEPS mla::viz)
