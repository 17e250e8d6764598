add_subdirectory(fixtures)
add_subdirectory(devices)
