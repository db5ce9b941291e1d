# The ogns executable: CLI sub-commands, the HTTP listener (Boost.Beast on
# Asio; HTTPS through OpenSSL libssl, server/http_server.h), job workers,
# configuration and logging (spdlog). No algorithms here.
file(GLOB_RECURSE ogns_server_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(FILTER ogns_server_srcs EXCLUDE REGEX ".*/main\\.cpp$")
# OBJECT, not STATIC: sub-commands register themselves from their own
# translation units (command_registry.h), which a static archive would drop.
add_library(ogns_server OBJECT ${ogns_server_srcs})
target_include_directories(ogns_server PUBLIC "${PROJECT_SOURCE_DIR}" "${CMAKE_BINARY_DIR}/generated")
target_link_libraries(ogns_server PUBLIC ogns_api Boost::headers spdlog::spdlog CLI11::CLI11 Threads::Threads CURL::libcurl
                      OpenSSL::SSL OpenSSL::Crypto
                      PRIVATE ogns_warnings)
target_compile_definitions(ogns_server PUBLIC BOOST_ASIO_NO_DEPRECATED)

add_executable(ogns main.cpp)
target_link_libraries(ogns PRIVATE ogns_server ogns_warnings)

# The operator dashboard (web/, issue 17): pages and vendored libraries
# copied next to the binary (build/server/web), where `ogns serve` finds
# them; installed to share/ogns/web beside bin/ogns.
# The copy runs on every build (0.3 MB, well under a second), so an `npm ci`
# after the first build or an edited page is always picked up.
add_custom_target(ogns_web ALL
  COMMAND "${CMAKE_COMMAND}" -DSRC=${PROJECT_SOURCE_DIR}/web -DDST=${CMAKE_CURRENT_BINARY_DIR}/web
          -P "${PROJECT_SOURCE_DIR}/cmake/copy_web_assets.cmake"
  COMMENT "dashboard: web/ and its vendored libraries -> ${CMAKE_CURRENT_BINARY_DIR}/web" VERBATIM)
add_dependencies(ogns ogns_web)

include(GNUInstallDirs)
install(TARGETS ogns RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/web/" DESTINATION ${CMAKE_INSTALL_DATADIR}/ogns/web)
