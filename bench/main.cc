#include <iostream>

#include "bench/cli.h"

int main(int argc, char** argv) { return vsplan::RunCli(argc, argv, std::cout, std::cerr); }
