# Dynamics tests, each against an independent reference: KDL's Newton-Euler (test-only
# dependency), Lagrange's equations by automatic differentiation, closed forms, energy.
find_package(orocos_kdl REQUIRED)

mla_add_test(NAME dyn_kdl_test SOURCES kdl_test.cpp LIBS mla::dyn ${orocos_kdl_LIBRARIES}
             LABEL dyn TIMEOUT 300)
target_include_directories(dyn_kdl_test SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
mla_add_test(NAME dyn_lagrange_test SOURCES lagrange_test.cpp LIBS mla::dyn LABEL dyn TIMEOUT 300)
mla_add_test(NAME dyn_properties_test SOURCES properties_test.cpp LIBS mla::dyn LABEL dyn
             TIMEOUT 300)
mla_add_test(NAME dyn_pendulum_test SOURCES pendulum_test.cpp LIBS mla::dyn LABEL dyn TIMEOUT 300)
mla_add_test(NAME dyn_alloc_test SOURCES alloc_test.cpp LIBS mla::dyn LABEL dyn)
mla_add_test(NAME dyn_model_test SOURCES model_test.cpp LIBS mla::dyn LABEL dyn)
mla_add_test(NAME dyn_energy_test SOURCES energy_test.cpp LIBS mla::dyn LABEL dyn TIMEOUT 300)
