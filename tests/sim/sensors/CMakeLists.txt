# tests of the sim sensors module
