/* vdtest — scenario defaults, maneuver type names and their KPI names. */
#include <stdio.h>
#include <string.h>

#include "vdtest/maneuver.h"
#include "vdtest/scenario.h"

void vd_scenario_defaults(vd_scenario *s)
{
    memset(s, 0, sizeof *s);
    s->maneuver.type = VD_MAN_OPEN_LOOP;
    s->maneuver.abs = -1;
    s->maneuver.brake_start = 1.0;
    s->maneuver.brake_pedal = 1.0;
    s->maneuver.brake_ramp = 0.2;
    s->maneuver.throttle = 1.0;
    s->maneuver.steer_start = 1.0;
    s->maneuver.steer_amplitude = 0.0;
    s->maneuver.steer_ramp = 0.15;
    s->maneuver.radius = 100.0;
    s->maneuver.hold_time = 8.0;
    s->road.mu = 1.0;
    s->road.half_width = 1e4; /* no road edge unless the scenario gives one */
    s->external.start = 0.0;
    s->external.end = 1e30;
    s->simulation.dt = 1e-3;
    s->simulation.duration = 10.0;
    s->simulation.output_rate = 100.0;
    s->simulation.format = VD_FMT_CSV_GZ;
    s->max_sideslip = 30.0 * 3.14159265358979323846 / 180.0;
    s->max_roll = 50.0 * 3.14159265358979323846 / 180.0;
    s->maneuver.start_station = 50.0;
    s->maneuver.cone_spacing = 23.0;
    s->maneuver.n_slalom_cones = 10;
    s->maneuver.amplitude = 1.9;
    s->maneuver.lane_offset = 3.5;
    s->maneuver.cone_radius = 0.15;
    s->maneuver.sine_frequency = 0.7;
    s->maneuver.dwell = 0.5;
    s->maneuver.sine_scale = 6.5;
    s->maneuver.sis_rate = 13.5 * 3.14159265358979323846 / 180.0;
    s->maneuver.brake_decel = 4.0;
    vd_driver_params *d = &s->driver;
    d->mode = VD_DRIVER_OPEN_LOOP;
    d->omega_lat = 3.0;
    d->zeta_lat = 1.0;
    d->omega_lon = 1.0;
    d->zeta_lon = 1.0;
    d->yaw_damping = 3.0; /* zero-dynamics damping 0.35 -> ~0.5 at 80 km/h (vedyna.c) */
    d->max_stw_angle = 720.0 * 3.14159265358979323846 / 180.0;
    d->max_stw_rate = 1000.0 * 3.14159265358979323846 / 180.0;
    d->max_pedal_rate = 10.0;
    d->delay = 0.0;
    /* 200 Hz: a driver's closed loop crosses over near 0.5 Hz (omega 3
     * rad/s); a zero-order hold of 5 ms adds ~2.5 ms of lag there (0.4 deg
     * of phase) and costs a fifth of the law's work */
    d->sample_time = 0.005;
    d->online_speed = 0;
    d->ay_fraction = 0.8;
    d->throttle_mode = VD_THROTTLE_CONTROL;
}

static const char *const type_names[] = {"open-loop", "acceleration", "braking", "step-steer",
                                         "steady-circle", "slalom", "iso3888-1", "iso3888-2",
                                         "sine-with-dwell", "braking-in-turn", "path"};

int vd_maneuver_type_from_name(const char *name)
{
    for (int i = 0; i < (int)(sizeof type_names / sizeof type_names[0]); i++)
        if (strcmp(name, type_names[i]) == 0)
            return i;
    return -1;
}

const char *vd_maneuver_type_name(vd_maneuver_type t)
{
    if ((int)t < 0 || (int)t >= (int)(sizeof type_names / sizeof type_names[0]))
        return "?";
    return type_names[t];
}

/* KPIs every run reports. */
static const char *const common_kpis[] = {"two_wheel_lift_time_s", "rollover_time_s",
                                          "rollover_station_m", "rollover_cone",
                                          "max_ay_mps2", "max_roll_deg", "max_yaw_rate_dps",
                                          "max_sideslip_deg", "final_speed_kmh"};
static const char *const accel_kpis[] = {"t_0_60_kmh_s", "t_0_100_kmh_s", "t_80_120_kmh_s",
                                         "t_402_m_s", "v_max_kmh"};
static const char *const braking_kpis[] = {
    "stopping_distance_m", "stopping_distance_corrected_m", "brake_speed_kmh", "mfdd_mps2",
    "max_yaw_deg", "max_lateral_deviation_m", "wheel_lock_time_s", "abs_slip_mean",
    "abs_slip_max", "time_to_stop_s"};
static const char *const step_kpis[] = {
    "speed_kmh", "yaw_rate_ss_dps", "ay_ss_mps2", "yaw_rate_gain_per_s", "response_time_s",
    "peak_response_time_s", "yaw_overshoot_pct", "sideslip_ss_deg", "roll_ss_deg",
    "roll_gradient_deg_per_g", "understeer_gradient_deg_per_g"};
static const char *const sine_kpis[] = {"sis_angle_deg", "sine_amplitude_deg", "yaw_rate_peak_dps",
                                        "yaw_ratio_1s_pct", "yaw_ratio_175s_pct",
                                        "lateral_displacement_m"};
static const char *const bit_kpis[] = {"ay_initial_mps2", "speed_initial_kmh", "decel_mean_mps2",
                                       "yaw_rate_ratio", "ay_ratio", "sideslip_change_deg",
                                       "path_deviation_m"};
static const char *const course_kpis[] = {"cone_hits", "max_path_error_m", "entry_speed_kmh",
                                          "min_speed_kmh"};
/* a path maneuver also reports how far it went (and, on a closed course,
 * the whole laps; NaN on an open road) */
static const char *const path_kpis[] = {"distance_m", "laps_completed", "mean_speed_kmh"};
static const char *const circle_kpis[] = {
    "understeer_gradient_deg_per_g", "steer_gradient_deg_per_g", "roll_gradient_deg_per_g",
    "sideslip_gradient_deg_per_g", "max_steady_ay_mps2", "max_radius_error_pct"};

#define ADD(list)                                                                        \
    for (size_t k = 0; k < sizeof list / sizeof list[0] && n < max; k++)                 \
    names[n++] = list[k]

int vd_maneuver_kpi_names(vd_maneuver_type t, const char **names, int max)
{
    int n = 0;
    switch (t) {
    case VD_MAN_ACCELERATION: ADD(accel_kpis); break;
    case VD_MAN_BRAKING: ADD(braking_kpis); break;
    case VD_MAN_STEP_STEER: ADD(step_kpis); break;
    case VD_MAN_STEADY_CIRCLE: ADD(circle_kpis); break;
    case VD_MAN_ISO3888_2:
        ADD(course_kpis);
        if (n < max)
            names[n++] = "max_pass_speed_kmh";
        break;
    case VD_MAN_SLALOM:
    case VD_MAN_ISO3888_1: ADD(course_kpis); break;
    case VD_MAN_PATH:
        ADD(course_kpis);
        ADD(path_kpis);
        break;
    case VD_MAN_SINE_DWELL: ADD(sine_kpis); break;
    case VD_MAN_BRAKING_TURN: ADD(bit_kpis); break;
    case VD_MAN_OPEN_LOOP: break;
    }
    ADD(common_kpis);
    return n;
}
