# Embedding shoal: two small programs built against an installed shoal, as a user's own project
# would be. tests/install/test_install.sh installs the build tree into a scratch prefix and builds
# this folder against it (the README's "Embedding shoal" section shows the same files).
cmake_minimum_required(VERSION 3.20)
project(shoal_embed LANGUAGES C)
set(CMAKE_C_STANDARD 11)

# The vehicle model alone: finds libyaml, GSL and LAPACK, not OctoMap or Cyclone DDS.
find_package(shoal REQUIRED COMPONENTS vehicle)
add_executable(embed_vehicle embed_vehicle.c)
target_link_libraries(embed_vehicle PRIVATE shoal::shoal_vehicle)

# The fleet stepper (vehicle + world + fleet), only when asked: a vehicle-only user never needs it.
option(EMBED_FLEET "Also build the fleet example" ON)
if(EMBED_FLEET)
  find_package(shoal REQUIRED COMPONENTS fleet)
  add_executable(embed_fleet embed_fleet.c)
  target_link_libraries(embed_fleet PRIVATE shoal::shoal_fleet)
endif()
