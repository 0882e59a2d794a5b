# The Groot2 reference harness (README in docs/guide/groot.md, "How it is checked"): links the
# BehaviorTree.CPP 4.10 install named by BTCPP_PREFIX (built with its Groot2 interface, so with
# ZeroMQ) and cppzmq's headers.
cmake_minimum_required(VERSION 3.16)
project(pegbt_groot_golden CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(behaviortree_cpp REQUIRED)
find_library(ZMQ_LIBRARY zmq REQUIRED)
add_executable(groot_golden groot_golden.cpp)
target_link_libraries(groot_golden PRIVATE BT::behaviortree_cpp ${ZMQ_LIBRARY})
