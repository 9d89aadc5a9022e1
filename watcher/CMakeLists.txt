add_executable(watcher main.cpp)
target_link_libraries(watcher PRIVATE swarmform_watch swarmform_node swarmform_launch
                      swarmform_transport fmt::fmt)
