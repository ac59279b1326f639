# rac_desk: the cell desk, a live browser view of the cell served by the daemon (issue 18).
# Boost.Beast is compiled in desk_server.cpp and desk_http_session.cpp only.
add_library(rac_desk STATIC
  desk_assets.cpp
  desk_endpoint.cpp
  desk_feed.cpp
  desk_http_session.cpp
  desk_protocol.cpp
  desk_server.cpp
  desk_status.cpp
)
target_include_directories(rac_desk PUBLIC ${PROJECT_SOURCE_DIR})
# Not unity-built: the two Beast files are the slowest of the project (34 s and 21 s at -O3),
# and in one unity TU they were the build's long pole (134 s under GCC's ASan, on one core); apart,
# the two compile side by side on the two cores.
set_target_properties(rac_desk PROPERTIES UNITY_BUILD OFF)
target_link_libraries(rac_desk PUBLIC rac_cell rac_console_text rac_io_console Boost::boost
                               PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog rac_warnings)
target_compile_definitions(rac_desk PRIVATE RAC_SOURCE_DESK_WWW="${CMAKE_CURRENT_SOURCE_DIR}/www")
install(DIRECTORY www DESTINATION share/rac/desk)
