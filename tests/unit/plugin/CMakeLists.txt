# tests: unit/plugin
