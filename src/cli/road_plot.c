/* vdtest road --plot — the road from above (plots/road.gp): the sampled
 * line and the road's edges (vd_road_edges: an OpenDRIVE road's outermost
 * drivable lane borders, a YAML road's half width; none when the road has
 * no edge), and an OpenDRIVE road's every lane border, go to temporary
 * CSVs beside the picture; gnuplot writes a
 * temporary PNG, checked complete and renamed; the temporaries are
 * removed whatever happens. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "vdtest/io.h"
#include "vdtest/road.h"

#define PLOT_POINTS 4000

static int edges_csv(const vd_road *r, vd_buf *b)
{
    double L = r->s0[r->n];
    int m = L > 0.0 ? PLOT_POINTS : 0;
    vd_buf_puts(b, "s,x,y,xl,yl,xr,yr\n");
    for (int i = 0; i <= m; i++) {
        double s = m ? L * i / m : 0.0, x, y, h, k, xl, yl, xr, yr, el, er;
        vd_road_point(r, s, 0.0, &x, &y, &h, &k);
        vd_road_edges(r, s, &el, &er);
        int edged = el < 1e3 && er > -1e3; /* a YAML road without half_width has none */
        vd_road_point(r, s, edged ? el : 0.0, &xl, &yl, &h, &k);
        vd_road_point(r, s, edged ? er : 0.0, &xr, &yr, &h, &k);
        if (edged)
            vd_buf_printf(b, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", s, x, y, xl, yl, xr,
                          yr);
        else
            vd_buf_printf(b, "%.10g,%.10g,%.10g,NaN,NaN,NaN,NaN\n", s, x, y);
    }
    return b->failed ? -1 : 0;
}

#define PLOT_LANES 8 /* lane borders drawn: ids -8 .. 8 */

/* An OpenDRIVE road's lane borders (every lane's outer border and the
 * centre lane), one gnuplot data block per lane id, NaN where the road has
 * no such lane; nothing for a YAML road (it has only its edges) */
static int borders_csv(const vd_road *r, vd_buf *b)
{
    const vd_road_ext *e = r->p ? r->p->ext : NULL;
    double L = r->s0[r->n];
    int m = e && L > 0.0 ? PLOT_POINTS / 4 : 0;
    for (int id = -PLOT_LANES; m && id <= PLOT_LANES; id++) {
        for (int i = 0; i <= m; i++) {
            double s = L * i / m, off, x, y, h, k;
            if (vd_road_ext_lane_border(e, s, id, &off)) {
                vd_road_point(r, s, off, &x, &y, &h, &k);
                vd_buf_printf(b, "%.10g,%.10g\n", x, y);
            } else {
                vd_buf_puts(b, "NaN,NaN\n");
            }
        }
        vd_buf_puts(b, "\n\n");
    }
    return b->failed ? -1 : 0;
}

static int draw(const char *png, const char *tcsv, const char *tbor, const char *tpng,
                const char *title)
{
    char gnuplot[PATH_MAX], scripts[PATH_MAX], script[PATH_MAX + 16];
    if (vd_plot_tools(gnuplot, sizeof gnuplot, scripts, sizeof scripts) != 0)
        return -1;
    snprintf(script, sizeof script, "%s/road.gp", scripts);
    vd_buf v = {0};
    vd_gp_str(&v, "table", tcsv);
    if (tbor)
        vd_gp_str(&v, "borders", tbor);
    vd_gp_str(&v, "out", tpng);
    vd_gp_str(&v, "title", title);
    int rc = v.failed ? -1 : vd_gnuplot_run("road", gnuplot, script, v.p);
    vd_buf_free(&v);
    char why[160];
    if (!rc && vd_plot_complete(tpng, "png", why, sizeof why) != 0) {
        fprintf(stderr, "vdtest road: %s: %s\n", png, why);
        rc = -1;
    }
    if (!rc && rename(tpng, png) != 0) {
        fprintf(stderr, "vdtest road: %s: %s\n", png, strerror(errno));
        rc = -1;
    }
    return rc;
}

int vd_road_plot(const char *png, const vd_road *r, const char *title)
{
    char tcsv[PATH_MAX], tbor[PATH_MAX], tpng[PATH_MAX];
    int k1 = snprintf(tcsv, sizeof tcsv, "%s.tmp.%ld.csv", png, (long)getpid());
    int k2 = snprintf(tpng, sizeof tpng, "%s.tmp.%ld.png", png, (long)getpid());
    int k3 = snprintf(tbor, sizeof tbor, "%s.tmp.%ld.lanes.csv", png, (long)getpid());
    if (k1 < 0 || k2 < 0 || k3 < 0 || (size_t)k1 >= sizeof tcsv || (size_t)k2 >= sizeof tpng ||
        (size_t)k3 >= sizeof tbor)
        return vd_usage_error("road", "--plot '%s': path too long", png);
    vd_buf b = {0}, lb = {0};
    if (edges_csv(r, &b) != 0 || borders_csv(r, &lb) != 0) {
        vd_buf_free(&b);
        vd_buf_free(&lb);
        fprintf(stderr, "vdtest road: out of memory\n");
        return VD_EXIT_INTERNAL;
    }
    vd_error err;
    size_t nlanes = lb.len;
    vd_status st = vd_write_file_atomic(tcsv, b.p, b.len, &err);
    if (st == VD_OK && nlanes)
        st = vd_write_file_atomic(tbor, lb.p, lb.len, &err);
    vd_buf_free(&b);
    vd_buf_free(&lb);
    if (st != VD_OK) {
        remove(tcsv);
        vd_print_error(&err);
        return vd_exit_code(st);
    }
    int rc = draw(png, tcsv, nlanes ? tbor : NULL, tpng, title);
    remove(tcsv);
    remove(tbor);
    remove(tpng);
    return rc ? VD_EXIT_INTERNAL : 0;
}
