# The ogns executable: CLI sub-commands, the HTTP listener (Boost.Beast on
# Asio), job workers, configuration and logging (spdlog). No algorithms here.
file(GLOB_RECURSE ogns_server_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(FILTER ogns_server_srcs EXCLUDE REGEX ".*/main\\.cpp$")
# OBJECT, not STATIC: sub-commands register themselves from their own
# translation units (command_registry.h), which a static archive would drop.
add_library(ogns_server OBJECT ${ogns_server_srcs})
target_include_directories(ogns_server PUBLIC "${PROJECT_SOURCE_DIR}" "${CMAKE_BINARY_DIR}/generated")
target_link_libraries(ogns_server PUBLIC ogns_api Boost::headers spdlog::spdlog CLI11::CLI11 Threads::Threads CURL::libcurl
                      PRIVATE ogns_warnings)
target_compile_definitions(ogns_server PUBLIC BOOST_ASIO_NO_DEPRECATED)

add_executable(ogns main.cpp)
target_link_libraries(ogns PRIVATE ogns_server ogns_warnings)
