# The reference runner: pegbt's exported XML loaded and ticked by the real BehaviorTree.CPP.
# Configure with -DCMAKE_PREFIX_PATH=<BehaviorTree.CPP install prefix> (build_btcpp.sh makes one).
cmake_minimum_required(VERSION 3.16)
project(pegbt_btcpp_runner LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# its install writes no version file: build_btcpp.sh records the commit it built
find_package(behaviortree_cpp REQUIRED)

add_executable(pegbt_btcpp_runner runner.cpp)
target_link_libraries(pegbt_btcpp_runner PRIVATE BT::behaviortree_cpp)
target_compile_options(pegbt_btcpp_runner PRIVATE -Wall -Wextra)
