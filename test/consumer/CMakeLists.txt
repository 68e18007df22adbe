# A downstream project: finds the installed RevisedDelaunay with find_package.
cmake_minimum_required(VERSION 3.16)
project(rd_consumer LANGUAGES CXX)
find_package(RevisedDelaunay 0.1 REQUIRED)
add_executable(rd_consumer main.cpp)
target_link_libraries(rd_consumer PRIVATE RevisedDelaunay::RevisedDelaunay)
