# Starting, watching and ending the processes of a run, and the launch plans of deploy/
# (no DDS: it only runs programs).
add_library(swarmform_launch STATIC src/launcher.cpp src/layout.cpp src/plan.cpp)
target_include_directories(swarmform_launch PUBLIC include)
target_link_libraries(swarmform_launch PUBLIC swarmform_core PRIVATE fmt::fmt yaml-cpp)
