// An empty test program: built only for the precompiled header the test executables share
// (tests/CMakeLists.txt).
