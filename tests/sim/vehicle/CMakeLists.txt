# tests of the sim vehicle module
