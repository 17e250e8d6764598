vfix_add_plugin(sim_master SOURCES sim_master.cpp LIBRARIES vfix_sim)
set_property(GLOBAL APPEND PROPERTY VFIX_BUNDLED_PLUGINS sim_master)
