# The Python package `openmla` (docs/python.md): the pybind11 extension _openmla over the
# libraries, and the pure-Python modules of python/openmla/ (the API, the campaign driver).
# The build puts the package at build/python/openmla, so that PYTHONPATH=build/python imports
# it from the source tree; `cmake --install` puts it under <prefix>/lib/python3/dist-packages.
find_package(nlohmann_json 3 REQUIRED)
# NO_EXTRAS: no link-time optimization (one serial link job, and its warning, per build).
pybind11_add_module(_openmla MODULE NO_EXTRAS
  src/module.cpp src/otg.cpp src/sea.cpp src/kin.cpp src/predict.cpp src/sim.cpp)
target_compile_options(_openmla PRIVATE ${MLA_WARNINGS})
target_link_libraries(_openmla PRIVATE mla::otg mla::sea mla::kin mla::predict mla::plan mla::sim
                      nlohmann_json::nlohmann_json)
set(MLA_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/openmla)
set_target_properties(_openmla PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MLA_PYTHON_PACKAGE_DIR})

# The pure-Python files and the stubs, copied next to the extension (configure_file re-runs
# when a file changes; CONFIGURE_DEPENDS notices new files).
file(GLOB_RECURSE MLA_PYTHON_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/openmla
     ${CMAKE_CURRENT_SOURCE_DIR}/openmla/*.py ${CMAKE_CURRENT_SOURCE_DIR}/openmla/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/openmla/py.typed)
foreach(f IN LISTS MLA_PYTHON_SOURCES)
  configure_file(openmla/${f} ${MLA_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
  get_filename_component(dir ${f} DIRECTORY)
  install(FILES openmla/${f} DESTINATION ${MLA_PYTHON_INSTALL_DIR}/openmla/${dir})
endforeach()
install(TARGETS _openmla LIBRARY DESTINATION ${MLA_PYTHON_INSTALL_DIR}/openmla)

if(MLA_BUILD_TESTS)
  # pytest through the pinned interpreter; the tests compare with the `mla` tool's outputs.
  set(pytest ${MLA_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
      -W ignore::DeprecationWarning:tornado.ioloop)
  set(env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "MLA_CLI=$<TARGET_FILE:mla>"
      "MLA_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "OMP_NUM_THREADS=1")
  add_test(NAME python_bindings
           COMMAND ${pytest} ${PROJECT_SOURCE_DIR}/tests/python/test_bindings.py
                   ${PROJECT_SOURCE_DIR}/tests/python/test_stubs.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME python_campaign
           COMMAND ${pytest} ${PROJECT_SOURCE_DIR}/tests/python/test_campaign.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_bindings python_campaign PROPERTIES ENVIRONMENT "${env}"
                       TIMEOUT 600 LABELS python)
  # The campaign tests start Dask clusters of two workers: alone, so that their timings hold.
  set_tests_properties(python_campaign PROPERTIES RUN_SERIAL TRUE)
endif()
