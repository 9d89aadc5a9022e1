# The roles of a distributed run (coordinator, group agent, robot agent) as message-driven
# state machines over an abstract bus, one file per role: no DDS in here.
add_library(swarmform_agents STATIC src/messages.cpp src/agent.cpp src/coordinator.cpp
            src/group_agent.cpp src/robot_agent.cpp src/in_process.cpp src/step_recorder.cpp
            src/goal_book.cpp)
target_include_directories(swarmform_agents PUBLIC include)
target_link_libraries(swarmform_agents PUBLIC swarmform_core PRIVATE fmt::fmt)
# GCC 12 reports moves of the Message variant as "maybe uninitialized" (a known false positive
# of its flow analysis on std::variant); every other warning stays an error.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(swarmform_agents PRIVATE -Wno-maybe-uninitialized)
endif()
