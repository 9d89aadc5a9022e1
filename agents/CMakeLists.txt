# The roles of a distributed run (coordinator, group agent, robot agent) as message-driven
# state machines over an abstract bus, one file per role: no DDS in here.
add_library(swarmform_agents STATIC src/messages.cpp src/agent.cpp src/coordinator.cpp
            src/group_agent.cpp src/robot_agent.cpp src/in_process.cpp)
target_include_directories(swarmform_agents PUBLIC include)
target_link_libraries(swarmform_agents PUBLIC swarmform_core PRIVATE fmt::fmt)
