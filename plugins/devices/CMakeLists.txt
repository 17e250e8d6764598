# bundled devices plugins: one add_subdirectory per plugin
