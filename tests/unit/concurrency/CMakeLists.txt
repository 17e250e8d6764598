# tests: unit/concurrency
