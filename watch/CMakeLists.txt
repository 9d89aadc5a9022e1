# The live view: what a watcher knows of a run and the web server that shows it (docs/watch.md).
# No DDS here: watcher/ feeds it from a bus. The page is built into the program from
# page/live.html, so it needs no file at run time and no network.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)  # the tests use it too
find_package(OpenSSL REQUIRED)

set(PAGE_CPP ${CMAKE_CURRENT_BINARY_DIR}/live_page.cpp)
add_custom_command(
  OUTPUT ${PAGE_CPP}
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/page/live.html -DOUT=${PAGE_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/page/live.html ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  COMMENT "embedding watch/page/live.html"
  VERBATIM)

add_library(swarmform_watch STATIC src/live_view.cpp src/server.cpp ${PAGE_CPP})
target_include_directories(swarmform_watch PUBLIC include)
target_link_libraries(swarmform_watch PUBLIC swarmform_agents nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::HTTPLIB OpenSSL::Crypto fmt::fmt Threads::Threads)
