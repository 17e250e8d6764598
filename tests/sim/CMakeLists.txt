# tests: sim
