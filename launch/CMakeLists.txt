# Starting, watching and ending the processes of a run (no DDS: it only runs programs).
add_library(swarmform_launch STATIC src/launcher.cpp)
target_include_directories(swarmform_launch PUBLIC include)
target_link_libraries(swarmform_launch PRIVATE fmt::fmt)
