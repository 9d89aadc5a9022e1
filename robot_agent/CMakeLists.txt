add_executable(robot_agent main.cpp)
target_link_libraries(robot_agent PRIVATE swarmform_node swarmform_transport fmt::fmt)
