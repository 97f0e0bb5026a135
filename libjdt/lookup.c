/* lookup.c - next-stage cost lookup shared by the solver and the API. */
#include "internal.h"

/* Blend two values with weight fr on b; a zero weight ignores its value,
 * so an infinite neighbour only counts when it carries weight. */
static inline double blend(double a, double b, double fr)
{
    if (fr <= 0.0)
        return a;
    if (fr >= 1.0)
        return b;
    return (1.0 - fr) * a + fr * b;
}

double lookup_cost(const double *V, const jdt_axis *ath, double hth,
                   const jdt_axis *aw, double hw, int interp, double th,
                   double w)
{
    const size_t nw = (size_t)aw->n;
    if (interp == JDT_INTERP_NEAREST) {
        const int32_t i = axis_nearest(ath, hth, th);
        const int32_t j = axis_nearest(aw, hw, w);
        return V[(size_t)i * nw + (size_t)j];
    } else {
        double fx, fy;
        const int32_t i = axis_cell(ath, hth, th, &fx);
        const int32_t j = axis_cell(aw, hw, w, &fy);
        const double *r0 = V + (size_t)i * nw + (size_t)j;
        const double *r1 = r0 + nw;
        const double a = blend(r0[0], r0[1], fy);
        const double b = blend(r1[0], r1[1], fy);
        return blend(a, b, fx);
    }
}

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
