// The pose test compiled as C++17: the header and its C usage must work from C++ too.
#include "test_pose.c"
