# The cell desk (issue 18): its parts, its server against bad input, the daemon with a
# WebSocket client, and the page in headless Chromium.
add_library(rac_test_desk_client STATIC desk_client.cpp)
target_include_directories(rac_test_desk_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rac_test_desk_client PUBLIC Boost::boost PRIVATE rac_warnings)

rac_add_gtest(rac_test_desk_feed
  SOURCES test_desk_feed.cpp
  LIBS rac_desk nlohmann_json::nlohmann_json
  LABELS "unit")

rac_add_gtest(rac_test_desk_server
  SOURCES test_desk_server.cpp
  LIBS rac_desk rac_test_desk_client nlohmann_json::nlohmann_json
  LABELS "integration" TIMEOUT 180)

rac_add_gtest(rac_test_desk_e2e
  SOURCES test_desk_e2e.cpp desk_daemon.cpp
  LIBS rac_test_desk_client rac_io_console nlohmann_json::nlohmann_json
  LABELS "integration" TIMEOUT 300)
add_dependencies(rac_test_desk_e2e rac cellsim)

rac_add_gtest(rac_test_desk_browser
  SOURCES test_desk_browser.cpp desk_daemon.cpp
  LIBS rac_test_desk_client rac_io_console nlohmann_json::nlohmann_json
  LABELS "integration" TIMEOUT 400)
add_dependencies(rac_test_desk_browser rac cellsim)
target_compile_definitions(rac_test_desk_browser PRIVATE
  RAC_DESK_SCREENSHOT="${CMAKE_CURRENT_BINARY_DIR}/desk-screenshot.png")
