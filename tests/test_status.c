/* po_strerror and po_version. */
#include <stdio.h>
#include <string.h>

#include "porient.h"
#include "testutil.h"

static void strerror_names_every_code(void **state)
{
    int i, j;
    (void)state;
    for (i = PO_OK; i <= PO_EUNSUPPORTED; i++) {
        const char *s = po_strerror((po_status)i);
        assert_non_null(s);
        assert_true(strlen(s) > 3);
        assert_string_not_equal(s, "unknown status code");
        for (j = PO_OK; j < i; j++)
            assert_string_not_equal(s, po_strerror((po_status)j));
    }
}

static void strerror_unknown_codes(void **state)
{
    (void)state;
    assert_string_equal(po_strerror((po_status)-1), "unknown status code");
    assert_string_equal(po_strerror((po_status)(PO_EUNSUPPORTED + 1)), "unknown status code");
    assert_string_equal(po_strerror((po_status)100000), "unknown status code");
}

static void status_values_are_stable(void **state)
{
    (void)state;
    /* released values never change (ABI.md) */
    assert_int_equal(PO_OK, 0);
    assert_int_equal(PO_EINVAL, 1);
    assert_int_equal(PO_ENONFINITE, 2);
    assert_int_equal(PO_ETOOFEW, 3);
    assert_int_equal(PO_EDEGENERATE, 4);
    assert_int_equal(PO_ENOCONVERGE, 5);
    assert_int_equal(PO_ENOMEM, 6);
    assert_int_equal(PO_ELAPACK, 7);
    assert_int_equal(PO_EPARSE, 8);
    assert_int_equal(PO_EIO, 9);
    assert_int_equal(PO_ECHEIRALITY, 10);
    assert_int_equal(PO_ECANCELLED, 11);
    assert_int_equal(PO_EWORKSPACE, 12);
    assert_int_equal(PO_EUNSUPPORTED, 13);
}

static void version_matches_header_and_build(void **state)
{
    char buf[64];
    (void)state;
    snprintf(buf, sizeof buf, "%d.%d.%d", PO_VERSION_MAJOR, PO_VERSION_MINOR, PO_VERSION_PATCH);
    assert_string_equal(po_version(), buf);
    assert_string_equal(po_version(), PORIENT_MESON_VERSION);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(strerror_names_every_code),
        cmocka_unit_test(strerror_unknown_codes),
        cmocka_unit_test(status_values_are_stable),
        cmocka_unit_test(version_matches_header_and_build),
    };
    return cmocka_run_group_tests_name("status", tests, NULL, NULL);
}
