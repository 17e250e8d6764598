# tests: unit/loop
