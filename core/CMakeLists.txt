# The algorithms: no DDS in here.
file(GLOB SWARMFORM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(swarmform_core STATIC ${SWARMFORM_CORE_SOURCES})
target_include_directories(swarmform_core PUBLIC include PRIVATE src)
# yaml-cpp is public: swarmform/yaml_reader.hpp hands out YAML::Node.
target_link_libraries(swarmform_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt
                      yaml-cpp PRIVATE Threads::Threads)
# No errno from math functions: sqrt becomes one instruction instead of a call guarded for
# negative arguments (the values are the same; nothing here reads errno).
target_compile_options(swarmform_core PRIVATE -fno-math-errno)
