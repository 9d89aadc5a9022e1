add_executable(coordinator main.cpp)
target_link_libraries(coordinator PRIVATE swarmform_node swarmform_transport fmt::fmt)
