# tests: unit/render
