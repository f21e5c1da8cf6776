# A project outside ffraster that uses an installed ffraster through find_package, the
# way the README shows. Built by .ci/steps/05-install.sh against a fresh install prefix.
cmake_minimum_required(VERSION 3.20)
project(ffraster_install_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ffraster REQUIRED)
add_executable(render_default main.cpp)
target_link_libraries(render_default PRIVATE ffraster::ffraster_io)
