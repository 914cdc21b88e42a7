/*
 * The mixed linear estimate of the trifocal tensor (EN §6.2, DE §5.2.1) with the weights of
 * points and lines estimated from the data: variance components (Förstner 1979; Koch 1999,
 * §3.6) on the rows weighted by their first-order covariances (three_images.c,
 * poi_trifocal_linear_vce_conditioned).
 */
#include <string.h>

#include "conditioning.h"
#include "internal.h"
#include "three_estimate.h"
#include "porient/three_images.h"

po_status po_trifocal_linear_vce(size_t npts, const double *x1, const double *x2,
                                 const double *x3, size_t nlines, const double *l1,
                                 const double *l2, const double *l3, double T[27],
                                 double factors[2])
{
    tri_input in;
    tri_work w;
    double Tc[27], Tout[27], f[2], *mem;
    int iters;
    po_status st = poi_trifocal_check_input(npts, x1, x2, x3, nlines, l1, l2, l3, T);
    if (st != PO_OK)
        return st;
    if (!factors)
        return PO_EINVAL;
    if (!POI_HAVE_MALLOC)
        return PO_EUNSUPPORTED;
    mem = (double *)poi_malloc(4 * N27 * N27 * sizeof(double));
    if (!mem)
        return PO_ENOMEM;
    poi_trifocal_set_input(&in, npts, x1, x2, x3, nlines, l1, l2, l3);
    st = poi_trifocal_linear_vce_conditioned(&in, &w, mem, Tc, f, &iters);
    poi_free(mem);
    if (st != PO_OK)
        return st;
    poi_uncondition_T(in.c, Tc, Tout);
    poi_scale_unit(Tout, 27);
    memcpy(T, Tout, sizeof Tout);
    memcpy(factors, f, sizeof f);
    return PO_OK;
}
