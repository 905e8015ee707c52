/* vdtest — maneuvers: inputs per step (open-loop driver, speed holding),
 * KPIs and the verdict. */
#ifndef VDTEST_MANEUVER_H
#define VDTEST_MANEUVER_H

#include "vdtest/scenario.h"

/* Names of the KPIs a maneuver type computes (for criteria validation and
 * docs). Returns the count; names[i] point to static strings. */
int vd_maneuver_kpi_names(vd_maneuver_type t, const char **names, int max);

/* "braking" -> VD_MAN_BRAKING; returns -1 for an unknown name. */
int vd_maneuver_type_from_name(const char *name);
const char *vd_maneuver_type_name(vd_maneuver_type t);

#endif
