# Identification tools: FRF (H1, coherence), step metrics, steady-state gain curve and K^-1,
# chirp excitation, modal peak picking. The Welch spectra are the sea module's.
if(NOT TARGET mla::sea OR NOT TARGET mla::viz)
  message(FATAL_ERROR "the ident module needs the sea and viz modules (MLA_ENABLE_MODULES)")
endif()
mla_add_module(NAME ident
  SOURCES table.cpp frf.cpp step.cpp gain_curve.cpp chirp.cpp modes.cpp PARSERS table.cpp
  PUBLIC_DEPS mla::viz Eigen3::Eigen
  PRIVATE_DEPS mla::core mla::sea)
