# cmake -DSRC=<repo>/web -DDST=<build>/server/web -P copy_web_assets.cmake
#
# The dashboard's served directory: the pages of web/ (index.html, *.css,
# js/*.js, docs images) and the vendored libraries from web/node_modules
# (npm ci, pinned by web/package-lock.json; deploy/install-deps.sh runs it),
# each with its licence. Nothing here is fetched at build or run time; when
# node_modules is missing the pages are copied without the libraries and
# the dashboard says which are missing.
if(NOT SRC OR NOT DST)
  message(FATAL_ERROR "copy_web_assets.cmake needs -DSRC and -DDST")
endif()
file(REMOVE_RECURSE "${DST}")
file(MAKE_DIRECTORY "${DST}/vendor/licenses")
file(COPY "${SRC}/index.html" "${SRC}/app.css" DESTINATION "${DST}")
file(COPY "${SRC}/js" DESTINATION "${DST}" FILES_MATCHING PATTERN "*.js")
# package:file-in-package:served-name
set(vendored
  "d3-array:dist/d3-array.min.js:d3-array.min.js"
  "d3-geo:dist/d3-geo.min.js:d3-geo.min.js"
  "topojson-client:dist/topojson-client.min.js:topojson-client.min.js"
  "uplot:dist/uPlot.iife.min.js:uPlot.iife.min.js"
  "uplot:dist/uPlot.min.css:uPlot.min.css"
  "world-atlas:countries-110m.json:countries-110m.json")
set(missing "")
foreach(v IN LISTS vendored)
  string(REPLACE ":" ";" parts "${v}")
  list(GET parts 0 pkg)
  list(GET parts 1 rel)
  list(GET parts 2 name)
  set(from "${SRC}/node_modules/${pkg}/${rel}")
  if(EXISTS "${from}")
    configure_file("${from}" "${DST}/vendor/${name}" COPYONLY)
    foreach(lic LICENSE LICENSE.md LICENSE.txt)
      if(EXISTS "${SRC}/node_modules/${pkg}/${lic}")
        configure_file("${SRC}/node_modules/${pkg}/${lic}" "${DST}/vendor/licenses/${pkg}.txt" COPYONLY)
        break()
      endif()
    endforeach()
  else()
    list(APPEND missing "${pkg}/${rel}")
  endif()
endforeach()
if(missing)
  message(WARNING "dashboard: vendored libraries missing (run 'npm ci' in web/, or deploy/install-deps.sh): ${missing}")
endif()
