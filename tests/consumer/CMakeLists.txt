# A robot program that uses the installed pushgn package, as CI builds it.
cmake_minimum_required(VERSION 3.25)
project(pushgn_consumer LANGUAGES C CXX)
find_package(pushgn 0.1 REQUIRED)
add_executable(consumer main.cpp c_consumer.c)
target_link_libraries(consumer PRIVATE pushgn::pushgn)
