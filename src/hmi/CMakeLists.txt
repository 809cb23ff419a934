# The operator's screen: its web server (cpp-httplib), the live feed from the controller, the
# replay of recorded runs, and the page built from web/ (three.js, uPlot; bundled by esbuild
# from the npm packages in web/node_modules, installed by scripts/install-deps) compiled in.
if(NOT TARGET mla::sim)
  message(FATAL_ERROR "the hmi module needs the sim module (MLA_ENABLE_MODULES)")
endif()
# Debian's cpp-httplib is compiled (libcpp-httplib): its pkg-config flags match the library's.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED cpp-httplib)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_program(MLA_NODE node REQUIRED)
set(MLA_HMI_WEB_DIR "${PROJECT_SOURCE_DIR}/web" CACHE PATH "The operator's screen's page sources")

set(page_dir ${CMAKE_CURRENT_BINARY_DIR}/page)
file(GLOB page_sources CONFIGURE_DEPENDS ${MLA_HMI_WEB_DIR}/src/* ${MLA_HMI_WEB_DIR}/index.html)
add_custom_command(
  OUTPUT ${page_dir}/index.html ${page_dir}/app.js ${page_dir}/app.css
  COMMAND ${MLA_NODE} ${MLA_HMI_WEB_DIR}/build.mjs ${page_dir}
  DEPENDS ${MLA_HMI_WEB_DIR}/build.mjs ${MLA_HMI_WEB_DIR}/package-lock.json ${page_sources}
  COMMENT "the operator's screen: bundling web/ (esbuild)"
  VERBATIM)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/assets.cpp
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/embed-assets
          ${CMAKE_CURRENT_BINARY_DIR}/assets.cpp ${page_dir}
  DEPENDS ${PROJECT_SOURCE_DIR}/scripts/embed-assets ${page_dir}/index.html ${page_dir}/app.js
          ${page_dir}/app.css
  COMMENT "the operator's screen: compiling the page in"
  VERBATIM)

mla_add_module(NAME hmi
  SOURCES frame.cpp alarm_list.cpp command_gate.cpp scene.cpp live_feed.cpp replay.cpp server.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/assets.cpp
  PARSERS command_gate.cpp
  PUBLIC_DEPS mla::sim
  PRIVATE_DEPS mla::core mla::connect ${HTTPLIB_LIBRARIES} nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(mla_hmi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(mla_hmi PRIVATE ${HTTPLIB_CFLAGS_OTHER})
