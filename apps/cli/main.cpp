// tpsmooth command line: parses arguments (CLI11), runs one subcommand, and
// is the only place that catches the library's errors.
#include <cstdio>

int main() {
    std::puts("tpsmooth");
    return 0;
}
