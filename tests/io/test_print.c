/* The exchange text output without stdio (src/io/print.c): the exact %.17g. */
#define _POSIX_C_SOURCE 200809L /* mkstemp, fdopen */
#include <float.h>
#include <locale.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"


/* The library's own %.17g (no stdio in the library) against the C library's printf, on
 * random bit patterns, subnormals, powers of ten and halfway cases of the rounding. */
static void test_format_g(void **state)
{
    static const double special[] = {0.1, 0.5, 1.0, 1e16, 1e17, 9.9999999999999995e16,
                                     1e-4, 1e-5, 0.00012345, 123456789012345678.0, 5e-324,
                                     2.2250738585072009e-308, 1.7976931348623157e308,
                                     0.30000000000000004, 100, 1e21, 1e22, 4.35, 2.5e-5};
    tu_rng r;
    size_t i, k, need;
    char out[1024], want[1024];
    double P[12];
    (void)state;
    tu_seed(&r, 17);
    for (i = 0; i < 4000; i++) {
        size_t len = 0;
        for (k = 0; k < 12; k++) {
            if (i == 0)
                P[k] = -special[k];
            else if (i == 1)
                P[k] = special[7 + k];
            else if (i % 3 == 0)
                P[k] = tu_random_double(&r);
            else if (i % 3 == 1)
                P[k] = ldexp(tu_uniform(&r, -1, 1), (int)tu_uniform(&r, -1074, 1024));
            else
                P[k] = floor(tu_uniform(&r, -1e6, 1e6)) / 8.0; /* short exact decimals */
            len += (size_t)snprintf(want + len, sizeof want - len, "%.17g%s", P[k],
                                    k % 3 == 2 ? "\n" : " ");
        }
        /* three numbers a line (po_vgg_write refuses a P that is not a camera) */
        for (k = 0, len = 0; k < 4; k++) {
            assert_int_equal(po_pix4d_write_offset(P + 3 * k, out + len, sizeof out - len,
                                                   &need),
                             PO_OK);
            len += need;
        }
        assert_string_equal(out, want);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_format_g),
    };
    return cmocka_run_group_tests_name("print", tests, NULL, NULL);
}
