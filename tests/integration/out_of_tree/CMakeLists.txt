# A plugin project outside the vfix tree, built against an installed vfix.
# This is what docs/plugin-guide.md tells an author to write.
cmake_minimum_required(VERSION 3.25)
project(point_spring LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(vfix 0.1 REQUIRED)
vfix_add_plugin(point_spring SOURCES point_spring.cpp)
