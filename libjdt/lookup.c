/* lookup.c - next-stage cost lookup shared by the solver and the API. */
#include "internal.h"

int terminal_ok(const jdt_problem *p, double hth, double tol, double th,
                double w, int (*feas)(const void *ud, int32_t i),
                const void *ud)
{
    const jdt_axis *a = &p->grid.theta3;
    if (!(fabs(w) <= tol))
        return 0;
    if (p->interp == JDT_INTERP_NEAREST)
        return feas(ud, axis_nearest(a, hth, th));
    else {
        double fx;
        const int32_t i = axis_cell(a, hth, th, &fx);
        if (fx < 1.0 && !feas(ud, i))
            return 0;
        if (fx > 0.0 && !feas(ud, i + 1))
            return 0;
        return 1;
    }
}
