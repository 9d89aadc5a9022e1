# One process of a distributed run around its agent: the loop (heartbeats, loss detection),
# the command line of the three roles, Ctrl-C and exit codes. No DDS: the `swarmform` front
# end links it without linking a DDS stack.
add_library(swarmform_node STATIC src/loop.cpp src/options.cpp src/process.cpp)
target_include_directories(swarmform_node PUBLIC include)
target_link_libraries(swarmform_node PUBLIC swarmform_agents CLI11::CLI11 PRIVATE fmt::fmt)
