# The roles of a distributed run (coordinator, group agent, robot agent) as message-driven
# state machines over an abstract bus: no DDS in here either.
add_library(swarmform_agents STATIC src/agents.cpp src/node.cpp)
target_include_directories(swarmform_agents PUBLIC include)
target_link_libraries(swarmform_agents PUBLIC swarmform_core)
