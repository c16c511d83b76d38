#include <mode13/mode13.hpp>
int main() { return mode13::kVersionMajor == MODE13_VERSION_MAJOR ? 0 : 1; }
