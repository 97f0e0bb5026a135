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

int grid_check_state(const jdt_grid *g, double theta3, double dtheta3,
                     jdt_error *err)
{
    if (theta3 < g->theta3.min || theta3 > g->theta3.max ||
        dtheta3 < g->dtheta3.min || dtheta3 > g->dtheta3.max)
        return err_set(err, JDT_E_START_OUTSIDE,
                       "(theta3, dtheta3) = (%.17g, %.17g) lies outside the "
                       "grid [%.17g, %.17g] x [%.17g, %.17g]",
                       theta3, dtheta3, g->theta3.min, g->theta3.max,
                       g->dtheta3.min, g->dtheta3.max);
    return JDT_OK;
}
