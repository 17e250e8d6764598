vfix_add_plugin(sim_slave SOURCES sim_slave.cpp LIBRARIES vfix_sim)
set_property(GLOBAL APPEND PROPERTY VFIX_BUNDLED_PLUGINS sim_slave)
