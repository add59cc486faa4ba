# A tiny downstream project: finds an installed SWAN with find_package(swan) and links it.
cmake_minimum_required(VERSION 3.25)
project(swan_consumer LANGUAGES CXX)
find_package(swan REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE swan::sim swan::io)
