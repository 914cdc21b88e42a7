/* Built against the *installed* library with pkg-config by check_install.sh. */
#include <stdio.h>
#include <string.h>

#include <porient.h>

int main(void)
{
    double x[3] = {0, 0, 1}, y[3] = {1, 1, 1}, l[3];
    po_join_points2(x, y, l);
    if (strcmp(po_version(), "0.1.0") < 0 || l[0] != -1.0 || l[1] != 1.0 || l[2] != 0.0) {
        fprintf(stderr, "unexpected result\n");
        return 1;
    }
    printf("consumer OK: porient %s, %s\n", po_version(), po_strerror(PO_OK));
    return 0;
}
