/* Status strings and the version (no locale, no global state). */
#include "porient/common.h"

#define PO_STR2(x) #x
#define PO_STR(x) PO_STR2(x)

const char *po_strerror(po_status status)
{
    switch (status) {
    case PO_OK: return "success";
    case PO_EINVAL: return "invalid argument (NULL pointer, bad size or option)";
    case PO_ENONFINITE: return "NaN or infinity in the input";
    case PO_ETOOFEW: return "too few observations";
    case PO_EDEGENERATE: return "degenerate configuration";
    case PO_ENOCONVERGE: return "iteration did not converge";
    case PO_ENOMEM: return "out of memory";
    case PO_ELAPACK: return "linear algebra kernel failed";
    case PO_EPARSE: return "parse error";
    case PO_EIO: return "input/output error";
    case PO_ECHEIRALITY: return "no solution puts a clear majority of points in front";
    case PO_ECANCELLED: return "cancelled by the caller";
    case PO_EWORKSPACE: return "workspace too small";
    case PO_EUNSUPPORTED: return "not supported by this build";
    }
    return "unknown status code";
}

const char *po_version(void)
{
    return PO_STR(PO_VERSION_MAJOR) "." PO_STR(PO_VERSION_MINOR) "." PO_STR(PO_VERSION_PATCH);
}
