# bundled devices plugins: one add_subdirectory per plugin
add_subdirectory(sim)  # the models the sim devices share (a static library)
add_subdirectory(sim_master)
add_subdirectory(sim_slave)
