add_executable(swarmform main.cpp)
target_link_libraries(swarmform PRIVATE swarmform_core CLI11::CLI11 fmt::fmt)
