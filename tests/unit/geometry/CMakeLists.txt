# tests: unit/geometry
