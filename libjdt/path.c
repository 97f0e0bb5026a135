/* path.c - the straight tip line and its rest-to-rest time profiles. */
#include "internal.h"

int path_validate(const jdt_path *p, jdt_error *err)
{
    static const char *const pt[4] = {"path.start[0]", "path.start[1]",
                                      "path.end[0]", "path.end[1]"};
    const double v[4] = {p->start[0], p->start[1], p->end[0], p->end[1]};
    int i;
    for (i = 0; i < 4; i++)
        if (!isfinite(v[i]))
            return err_set(err, JDT_E_POINT, "%s = %.17g: must be finite",
                           pt[i], v[i]);
    if (!(isfinite(p->duration) && p->duration > 0.0))
        return err_set(err, JDT_E_DURATION,
                       "path.duration = %.17g: must be finite and > 0",
                       p->duration);
    if (p->profile != JDT_PROFILE_QUINTIC && p->profile != JDT_PROFILE_CUBIC)
        return err_set(err, JDT_E_PROFILE,
                       "path.profile = %d: must be JDT_PROFILE_QUINTIC (0) or "
                       "JDT_PROFILE_CUBIC (1)",
                       p->profile);
    return JDT_OK;
}

void path_profile(const jdt_path *p, double t, double s[3])
{
    const double T = p->duration;
    double u = t / T;
    if (u < 0.0)
        u = 0.0;
    if (u > 1.0)
        u = 1.0;
    if (p->profile == JDT_PROFILE_CUBIC) {
        s[0] = u * u * (3.0 - 2.0 * u);
        s[1] = 6.0 * u * (1.0 - u) / T;
        s[2] = (6.0 - 12.0 * u) / (T * T);
    } else {
        const double u2 = u * u, u3 = u2 * u;
        s[0] = u3 * (10.0 + u * (-15.0 + 6.0 * u));
        s[1] = 30.0 * u2 * (1.0 + u * (-2.0 + u)) / T;
        s[2] = 60.0 * u * (1.0 + u * (-3.0 + 2.0 * u)) / (T * T);
    }
}

void path_point(const jdt_path *p, double t, double x[2], double xd[2],
                double xdd[2])
{
    double s[3];
    const double dx = p->end[0] - p->start[0], dy = p->end[1] - p->start[1];
    path_profile(p, t, s);
    if (x) {
        x[0] = p->start[0] + s[0] * dx;
        x[1] = p->start[1] + s[0] * dy;
    }
    if (xd) {
        xd[0] = s[1] * dx;
        xd[1] = s[1] * dy;
    }
    if (xdd) {
        xdd[0] = s[2] * dx;
        xdd[1] = s[2] * dy;
    }
}

int jdt_path_eval(const jdt_path *path, double t, double x[2], double xd[2],
                  double xdd[2], jdt_error *err)
{
    int rc;
    if (!path)
        return err_set(err, JDT_E_NULL, "path is NULL");
    if ((rc = path_validate(path, err)))
        return rc;
    if (!isfinite(t))
        return err_set(err, JDT_E_ARGUMENT, "t = %.17g: must be finite", t);
    path_point(path, t, x, xd, xdd);
    return JDT_OK;
}
