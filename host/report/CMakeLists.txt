# np_report: the report page (plots, network drawing, 3-D replay) and its live server.
#
# The page's libraries (three.js, uPlot) come from the npm registry, pinned by
# web/package-lock.json and installed by .ci/install-deps (npm ci); esbuild bundles them with the
# page's own scripts, and embed_text puts the page into the binary, so that a report opens from
# disk with no network.
set(NP_WEB ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(NP_ESBUILD ${NP_WEB}/node_modules/.bin/esbuild)
foreach(f ${NP_ESBUILD} ${NP_WEB}/node_modules/three/package.json
          ${NP_WEB}/node_modules/uplot/dist/uPlot.min.css)
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "${f} is missing: the report page's libraries are not installed. "
                        "Run: bash .ci/install-deps (it runs npm ci in host/report/web)")
  endif()
endforeach()
find_program(NP_NODE node REQUIRED)

add_executable(np_embed_text tools/embed_text.cpp)
target_link_libraries(np_embed_text PRIVATE np_warnings)

file(GLOB NP_WEB_SCRIPTS CONFIGURE_DEPENDS ${NP_WEB}/src/*.js)
set(NP_BUNDLE ${CMAKE_CURRENT_BINARY_DIR}/report_bundle.js)
add_custom_command(
  OUTPUT ${NP_BUNDLE}
  COMMAND ${NP_ESBUILD} ${NP_WEB}/src/main.js --bundle --format=iife --minify --target=es2020
          --log-level=warning --outfile=${NP_BUNDLE}
  DEPENDS ${NP_WEB_SCRIPTS} ${NP_WEB}/package-lock.json
  WORKING_DIRECTORY ${NP_WEB}
  COMMENT "Bundling the report page's scripts with three.js and uPlot"
  VERBATIM)
set(NP_ASSETS ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp)
add_custom_command(
  OUTPUT ${NP_ASSETS}
  COMMAND np_embed_text ${NP_ASSETS} report_assets
          page_html=${NP_WEB}/page.html page_css=${NP_WEB}/report.css
          uplot_css=${NP_WEB}/node_modules/uplot/dist/uPlot.min.css page_js=${NP_BUNDLE}
          three_license=${NP_WEB}/node_modules/three/LICENSE
          uplot_license=${NP_WEB}/node_modules/uplot/LICENSE
  DEPENDS np_embed_text ${NP_BUNDLE} ${NP_WEB}/page.html ${NP_WEB}/report.css
          ${NP_WEB}/package-lock.json
  COMMENT "Embedding the report page"
  VERBATIM)

pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

add_library(np_report src/report_data.cpp src/report_page.cpp src/live_server.cpp ${NP_ASSETS})
target_include_directories(np_report PUBLIC include)
target_link_libraries(np_report PUBLIC np_host_lib nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::HTTPLIB np_warnings)
