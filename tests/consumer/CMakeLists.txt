# Robot programs that use the installed pushgn package, as CI builds them (static or shared,
# whichever was installed): prediction alone links pushgn::pushgn, planning pushgn::planner.
cmake_minimum_required(VERSION 3.25)
project(pushgn_consumer LANGUAGES C CXX)
find_package(pushgn 0.3 REQUIRED)
add_executable(consumer_predict predict.cpp predict_c.c)
target_link_libraries(consumer_predict PRIVATE pushgn::pushgn)
add_executable(consumer_plan plan.cpp plan_c.c)
target_link_libraries(consumer_plan PRIVATE pushgn::planner)
