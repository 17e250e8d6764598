# tests: unit/register
