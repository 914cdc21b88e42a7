/* The exchange text layer (src/io/scan.c): numbers as the strict reader scans them. */
#define _POSIX_C_SOURCE 200809L /* mkstemp, fdopen */
#include <float.h>
#include <locale.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"


/* Numbers: the scanner takes exactly [-+]d[.d][e[-+]d] and converts as strtod does in the
 * C locale (compared on %.17g strings of random doubles and on decimal edge cases). */
static void test_numbers(void **state)
{
    static const char *const ok[] = {"0", "-0", "+1", "0.1", "1e-320", "2.2250738585072014e-308",
                                     "1.7976931348623157e308", "123456789012345678901234567890",
                                     "0.30000000000000004", "9007199254740993", "1E+5", NULL};
    const char head[] = "porient-cameras 1.0\nunits m\norigin centre\nyaxis down\nimage a\n"
                        "size 0 0\nP 1 0 0 ";
    const char tail[] = " 0 1 0 0 0 0 1 0\nend\n";
    char text[512];
    po_camera cam;
    size_t n, ng, i;
    tu_rng r;
    (void)state;
    for (i = 0; ok[i]; i++) {
        int len = snprintf(text, sizeof text, "%s%s%s", head, ok[i], tail);
        assert_int_equal(po_exchange_read(text, (size_t)len, NULL, &cam, 1, NULL, 0, &n, &ng,
                                          NULL), PO_OK);
        assert_true(cam.P[3] == strtod(ok[i], NULL));
        assert_true(signbit(cam.P[3]) == signbit(strtod(ok[i], NULL)));
    }
    tu_seed(&r, 5);
    for (i = 0; i < 2000; i++) {
        double v = tu_random_double(&r), back;
        char num[40];
        int len;
        snprintf(num, sizeof num, "%.17g", v);
        len = snprintf(text, sizeof text, "%s%s%s", head, num, tail);
        assert_int_equal(po_exchange_read(text, (size_t)len, NULL, &cam, 1, NULL, 0, &n, &ng,
                                          NULL), PO_OK);
        back = cam.P[3];
        assert_int_equal(memcmp(&back, &v, sizeof v), 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_numbers),
    };
    return cmocka_run_group_tests_name("scan", tests, NULL, NULL);
}
