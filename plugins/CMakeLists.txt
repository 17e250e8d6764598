add_subdirectory(fixtures)
add_subdirectory(behaviors)
add_subdirectory(devices)
