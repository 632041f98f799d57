#include "librarian/app/cli.h"

int main(int argc, char** argv) { return librarian::app::run_cli(argc, argv); }
