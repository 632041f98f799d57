# a consumer of the installed package: find_package(librarian) and link its targets
cmake_minimum_required(VERSION 3.25)
project(librarian_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(librarian 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE librarian::kinematics librarian::sim)
