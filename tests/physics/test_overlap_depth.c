/* The overlap check's depth (robots/README.md: modules must not overlap)
 * against geometry rather than against its own output: two M-TRAN modules
 * placed alike, one shifted by d across its long axis, overlap by the
 * module's width less d, so the reported depth falls by exactly as much as
 * the shift grows (to the message's 0.1 mm); shifted by more than the
 * width they do not overlap. */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tp_util.h"

/* The depth in mm the loader reports for a shift of dz metres, or -1 when
 * it reports no overlap. */
static double depth_mm(double dz, char *msg, size_t len)
{
    char text[512];
    snprintf(text, sizeof text,
             "name: two\nlattice: 0.1\nmodules:\n  - {name: a, type: mtran, pos: [0, 0, 0]}\n"
             "  - {name: b, type: mtran, pos: [0, 0, %.6f]}\n", dz / 0.1);
    sh_err err = {0};
    rb_model *m = tp_load_text(text, &err, NULL, 0);
    cr_assert_null(m, "two unconnected modules never load");
    snprintf(msg, len, "%s", err.msg);
    const char *p = strstr(err.msg, "overlap by ");
    return p ? strtod(p + strlen("overlap by "), NULL) : -1;
}

Test(overlap_depth, depth_falls_as_the_shift_grows)
{
    char msg[1024];
    double d[4];
    const double dz[4] = {0.005, 0.015, 0.025, 0.035};
    for (int i = 0; i < 4; i++) {
        d[i] = depth_mm(dz[i], msg, sizeof msg);
        cr_assert_gt(d[i], 0, "a shift of %g m overlaps: %s", dz[i], msg);
    }
    for (int i = 0; i + 1 < 4; i++)
        cr_expect(fabs((d[i] - d[i + 1]) - 10.0) <= 0.15, "%.1f mm at %g m, %.1f mm at %g m: 10 mm apart",
                  d[i], dz[i], d[i + 1], dz[i + 1]);
    cr_log_info("depths %.1f %.1f %.1f %.1f mm", d[0], d[1], d[2], d[3]);
    /* the width: depth + shift is the same for every shift */
    double width = d[0] + 5.0;
    cr_expect(width > 40 && width < 100, "an M-TRAN module %.1f mm across", width);
    cr_expect_eq(depth_mm((width + 2) / 1000, msg, sizeof msg), -1, "shifted past its width: %s", msg);
    cr_expect(strstr(msg, "not connected"), "then the only fault is the missing connection: %s", msg);
}
