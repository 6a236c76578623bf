#include <unistd.h>

#include <iostream>

#include "bench/cli.h"

int main(int argc, char** argv) {
  // Standard output through a buffer that keeps the reason of a failed write: `vsplan ... > /dev/full` is
  // exit 3 with one line, not 0 (issue 25).
  vsplan::StandardOutput buffer;
  std::ostream out(&buffer);
  if (::isatty(1)) out.setf(std::ios::unitbuf);  // a terminal sees each line when it is printed
  const int code = vsplan::RunCli(argc, argv, out, std::cerr);
  return vsplan::FinishStandardOutput(code, buffer, std::cerr);
}
