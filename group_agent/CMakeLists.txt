add_executable(group_agent main.cpp)
target_link_libraries(group_agent PRIVATE swarmform_node swarmform_transport fmt::fmt)
