/*
 * paper_loop.c: the paper's closed loop (docs/model.md, scenario `paper-asmdc`) in C, with
 * the controllers of wmr through its C ABI (capi/include/wmr.h, libwmr_capi.a).
 *
 * The plant, the reference and the disturbance are written here from docs/model.md; the
 * laws (backstepping, eq 7, and ASMDC, eqs 24-25) are the very controllers the simulator
 * runs. The order of operations is the simulator's (docs/model.md, section 8): at each
 * t_k = k dt the controllers read the true state at t_k, the torque is computed (and the
 * controllers' own states advance inside the step calls), then the torque is held over one
 * RK4 step of dt with the disturbance evaluated at each stage time.
 *
 * Prints the RMS and max of the position error over the windows 5-10 s and 15-30 s, one per
 * line ("window 5-10s rms <x> max <y>", %.17g), after showing how a refused parameter and a
 * refused (NaN) measurement are reported. The refused step changes nothing: the numbers are
 * those of a run without it. Exit status 0 on success.
 *
 * Build (see examples/c/README.md):
 *   cc -std=c99 -Wall -Wextra -O2 -ffp-contract=off -Icapi/include examples/c/paper_loop.c \
 *      target/release/libwmr_capi.a -lm -lpthread -ldl -o paper_loop
 */

#include <math.h>
#include <stdio.h>

#include "wmr.h"

/* The value of Rust's std::f64::consts::PI (M_PI is not C99). */
#define PI 3.14159265358979323846

/* Section 9: the actual plant, which the controllers do not know. */
#define MASS 6.0
#define INERTIA 5.0
#define WHEEL_RADIUS 0.03
#define HALF_TRACK 0.15

/* Section 9: horizon and steps (h = dt, the controller runs every step). */
#define DT 1e-3
#define STEPS 30000 /* t_end / dt = 30 / 0.001 */

/* The plant state X = (x, y, phi, v, w). */
typedef struct {
    double x[5];
} State;

/* Section 9: delta = (2 sin 3t, 2 cos 3t) (m/s^2, rad/s^2) for t > 10 s, zero before, added
 * to nu' (acceleration level, eq 19). */
static void disturbance(double t, double delta[2]) {
    if (t <= 10.0) {
        delta[0] = 0.0;
        delta[1] = 0.0;
        return;
    }
    delta[0] = 2.0 * sin(3.0 * t);
    delta[1] = 2.0 * cos(3.0 * t);
}

/* Section 3: X' = f(X, tau, delta) with the ACTUAL m, I, r, b:
 * x' = v cos phi, y' = v sin phi, phi' = w,
 * v' = (tau_r + tau_l) / (r m) + d_v,  w' = b (tau_r - tau_l) / (r I) + d_w. */
static State derivative(const State *s, const double tau[2], const double delta[2]) {
    State d;
    double phi = s->x[2], v = s->x[3], w = s->x[4];
    d.x[0] = v * cos(phi);
    d.x[1] = v * sin(phi);
    d.x[2] = w;
    d.x[3] = (tau[0] + tau[1]) / (WHEEL_RADIUS * MASS) + delta[0];
    d.x[4] = HALF_TRACK * (tau[0] - tau[1]) / (WHEEL_RADIUS * INERTIA) + delta[1];
    return d;
}

/* X + h k, component-wise. */
static State add_scaled(const State *s, double h, const State *k) {
    State r;
    int i;
    for (i = 0; i < 5; i++) {
        r.x[i] = s->x[i] + h * k->x[i];
    }
    return r;
}

/* Section 8: one classic RK4 step of dt from t_j = j dt with tau held, the disturbance at
 * t_j, t_j + dt/2 (twice) and t_{j+1} = (j + 1) dt. */
static State rk4_step(long j, const State *s, const double tau[2]) {
    double t = (double)j * DT, half = 0.5 * DT, sixth = DT / 6.0;
    double d_start[2], d_mid[2], d_end[2];
    State k1, k2, k3, k4, a, r;
    int i;
    disturbance(t, d_start);
    disturbance(t + half, d_mid);
    disturbance((double)(j + 1) * DT, d_end);
    k1 = derivative(s, tau, d_start);
    a = add_scaled(s, half, &k1);
    k2 = derivative(&a, tau, d_mid);
    a = add_scaled(s, half, &k2);
    k3 = derivative(&a, tau, d_mid);
    a = add_scaled(s, DT, &k3);
    k4 = derivative(&a, tau, d_end);
    for (i = 0; i < 5; i++) {
        r.x[i] = s->x[i] + sixth * (k1.x[i] + 2.0 * k2.x[i] + 2.0 * k3.x[i] + k4.x[i]);
    }
    return r;
}

/* Section 4: the reference robot on x_r = 0.3 + 0.2 t, y_r = 0.5 + 0.25 sin(0.2 pi t), in
 * closed form from the curve's derivatives (as RefSample::from_curve). */
static WmrReference reference(double t) {
    const double a = 0.25, om = 0.2 * PI;
    double s = sin(om * t), c = cos(om * t);
    double xd = 0.2, yd = a * om * c;
    double xdd = 0.0, ydd = -a * om * om * s;
    double xddd = 0.0, yddd = -a * om * om * om * c;
    double v2 = xd * xd + yd * yd, v = sqrt(v2);
    double cross = xd * ydd - yd * xdd, dot = xd * xdd + yd * ydd;
    WmrReference r;
    r.pose.x = 0.3 + 0.2 * t;
    r.pose.y = 0.5 + a * s;
    r.pose.phi = atan2(yd, xd);
    r.nu[0] = v;
    r.nu[1] = cross / v2;
    r.nu_dot[0] = dot / v;
    r.nu_dot[1] = (xd * yddd - yd * xddd) / v2 - 2.0 * cross * dot / (v2 * v2);
    return r;
}

/* Section 9, "Metrics": a window [start, end] takes the samples with start <= t_k <= end,
 * with the tolerance 1e-9 (1 + |t|) that core/src/metrics.rs uses. */
typedef struct {
    const char *name;
    double start, end;
    long n;
    double sum_e2, max_e;
} Window;

static void observe(Window *w, double t, double e) {
    double tol = 1e-9 * (1.0 + fabs(t));
    if (t >= w->start - tol && t <= w->end + tol) {
        w->n += 1;
        w->sum_e2 += e * e;
        if (e > w->max_e) {
            w->max_e = e;
        }
    }
}

int main(void) {
    /* The controller's NOMINAL model (section 9): m0 = 4, I0 = 3.75, r0 = 0.03, b0 = 0.15. */
    WmrSetup setup = {0};
    WmrBacksteppingParams bs = {0};
    WmrAsmdcParams asmdc = {0}, bad;
    WmrError err;
    WmrKinematic *kin;
    WmrDynamic *dyn;
    Window windows[2] = {{"5-10s", 5.0, 10.0, 0, 0.0, 0.0}, {"15-30s", 15.0, 30.0, 0, 0.0, 0.0}};
    State x = {{0.0, 0.0, 0.0, 0.0, 0.0}}; /* at rest at the origin */
    long k;
    int i;

    setup.control_period = DT;
    setup.mass = 4.0;
    setup.inertia = 3.75;
    setup.wheel_radius = 0.03;
    setup.half_track = 0.15;
    bs.k1 = 10.0;
    bs.k2 = 25.0;
    bs.k3 = 10.0;
    asmdc.beta = 5.0;
    asmdc.eps[0] = asmdc.eps[1] = 0.05;
    asmdc.rho[0] = asmdc.rho[1] = 50.0;
    /* gamma0, sigma and dead_zone stay 0: the paper's law. */

    /* The error path: a negative adaptation gain is refused, never run. */
    bad = asmdc;
    bad.rho[1] = -50.0;
    dyn = wmr_asmdc_new(&setup, &bad, &err);
    if (dyn != NULL || err.code != WMR_ERROR_PARAMETER) {
        fprintf(stderr, "a negative rho was not refused\n");
        wmr_dynamic_free(dyn);
        return 1;
    }
    printf("refused code %d field %s message %s\n", (int)err.code, err.field, err.message);

    kin = wmr_backstepping_new(&setup, &bs, &err);
    if (kin == NULL) {
        fprintf(stderr, "backstepping: %s\n", err.message);
        return 1;
    }
    dyn = wmr_asmdc_new(&setup, &asmdc, &err);
    if (dyn == NULL) {
        fprintf(stderr, "asmdc: %s\n", err.message);
        wmr_kinematic_free(kin);
        return 1;
    }

    /* A glitching encoder: a NaN velocity is refused before it reaches the controller, the
     * output is left as it was and the controller's state untouched. */
    {
        WmrDynamicInput glitch = {0.0, {0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}};
        WmrDynamicOutput held;
        int rc;
        glitch.nu[0] = NAN;
        held.tau[0] = 0.25;
        held.tau[1] = -0.25;
        rc = wmr_dynamic_step(dyn, &glitch, &held);
        if (rc != WMR_ERROR_NONFINITE_INPUT || held.tau[0] != 0.25 || held.tau[1] != -0.25 ||
            wmr_dynamic_step_error(dyn, &err) != WMR_OK) {
            fprintf(stderr, "a NaN velocity was not refused (code %d)\n", rc);
            wmr_kinematic_free(kin);
            wmr_dynamic_free(dyn);
            return 1;
        }
        printf("refused step code %d field %s message %s\n", rc, err.field, err.message);
    }

    for (k = 0; k <= STEPS; k++) {
        /* t_k as a whole multiple of dt, never by summing. */
        double t = (double)k * DT;
        WmrKinematicInput ki;
        WmrKinematicOutput ko;
        WmrDynamicInput di;
        WmrDynamicOutput dout;
        double e;

        /* The controllers read the true state at t_k and the reference at t_k. */
        ki.t = t;
        ki.pose.x = x.x[0];
        ki.pose.y = x.x[1];
        ki.pose.phi = x.x[2];
        ki.nu[0] = x.x[3];
        ki.nu[1] = x.x[4];
        ki.reference = reference(t);
        if (wmr_kinematic_step(kin, &ki, &ko) != WMR_OK) {
            fprintf(stderr, "kinematic step failed at t = %g\n", t);
            return 1;
        }
        di.t = t;
        di.nu[0] = x.x[3];
        di.nu[1] = x.x[4];
        di.nu_c[0] = ko.nu_c[0];
        di.nu_c[1] = ko.nu_c[1];
        di.nu_c_dot[0] = ko.nu_c_dot[0];
        di.nu_c_dot[1] = ko.nu_c_dot[1];
        if (wmr_dynamic_step(dyn, &di, &dout) != WMR_OK) {
            fprintf(stderr, "dynamic step failed at t = %g\n", t);
            return 1;
        }

        /* Position error sqrt(e1^2 + e2^2) of the error the step computed (hypot, as
         * PoseError::position). */
        e = hypot(ko.error[0], ko.error[1]);
        for (i = 0; i < 2; i++) {
            observe(&windows[i], t, e);
        }

        /* The torque at the last sample is computed but never applied. */
        if (k == STEPS) {
            break;
        }
        x = rk4_step(k, &x, dout.tau);
        for (i = 0; i < 5; i++) {
            if (!isfinite(x.x[i])) {
                fprintf(stderr, "the state diverged at t = %g\n", t);
                return 1;
            }
        }
    }

    for (i = 0; i < 2; i++) {
        double n = windows[i].n > 0 ? (double)windows[i].n : 1.0;
        printf("window %s rms %.17g max %.17g\n", windows[i].name, sqrt(windows[i].sum_e2 / n),
               windows[i].max_e);
    }
    wmr_kinematic_free(kin);
    wmr_dynamic_free(dyn);
    return 0;
}
