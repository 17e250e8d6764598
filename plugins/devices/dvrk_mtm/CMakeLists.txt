vfix_add_plugin(dvrk_mtm SOURCES dvrk_mtm.cpp streamer_link.cpp LIBRARIES vfix_devio Threads::Threads)
set_property(GLOBAL APPEND PROPERTY VFIX_BUNDLED_PLUGINS dvrk_mtm)
