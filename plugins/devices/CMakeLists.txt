# bundled devices plugins: one add_subdirectory per plugin (the simulation
# models they run are engine/sim's vfix_sim)
add_subdirectory(sim_master)
add_subdirectory(sim_slave)
