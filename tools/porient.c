/*
 * porient — the command-line tool. One binary with subcommands (PROJ cs2cs style): reads
 * files or stdin, writes stdout, errors on stderr; sysexits-style exit codes.
 */
#include <stdio.h>
#include <string.h>

#include "porient.h"

#define EX_OK 0
#define EX_USAGE 2 /* command line usage error */

static void usage(FILE *f)
{
    fprintf(f,
            "usage: porient [--version] [--help] COMMAND [ARGS]\n"
            "\n"
            "Photogrammetric orientation from points and lines (Förstner's procedures).\n"
            "\n"
            "options:\n"
            "  --version   print the library version and exit\n"
            "  --help      print this help and exit\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return EX_USAGE;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("porient %s\n", po_version());
        return EX_OK;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        usage(stdout);
        return EX_OK;
    }
    fprintf(stderr, "porient: unknown command '%s' (try 'porient --help')\n", argv[1]);
    return EX_USAGE;
}
