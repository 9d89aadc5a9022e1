add_executable(swarmform main.cpp run.cpp keys.cpp)
target_link_libraries(swarmform PRIVATE swarmform_core swarmform_node swarmform_launch swarmform_keystore CLI11::CLI11 fmt::fmt)
# `swarmform run` starts these from its own folder.
add_dependencies(swarmform coordinator group_agent robot_agent watcher)
