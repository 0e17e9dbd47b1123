/* Hand-written C peer of geardyn's fixed-step RK4 on the dimensionless spur
 * pair (Kahraman & Singh 1990 form, harmonic stiffness, no switching damping,
 * no fluctuating load, error phase 0):
 *   x'' + 2 zeta x' + (1 + kappa cos W t) g(x) = Fm + e W^2 sin W t
 *   g(x) = x - b (x > b), 0 (|x| <= b), x + b (x < -b)
 * Same step h = 2 pi / W / 64 and the same start as crates/geardyn/examples/peer_rk4.rs.
 * Usage: spur_rk4 steps zeta kappa W Fm e b x0
 */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double zeta, kappa, W, Fm, e, b;

static inline void rhs(double t, const double *x, double *d) {
    double s, c;
    sincos(W * t, &s, &c);
    double g = x[0] > b ? x[0] - b : (x[0] < -b ? x[0] + b : 0.0);
    d[0] = x[1];
    d[1] = Fm + e * W * W * s - 2.0 * zeta * x[1] - (1.0 + kappa * c) * g;
}

int main(int argc, char **argv) {
    if (argc < 9) {
        fprintf(stderr, "usage: %s steps zeta kappa W Fm e b x0\n", argv[0]);
        return 2;
    }
    long steps = atol(argv[1]);
    zeta = atof(argv[2]); kappa = atof(argv[3]); W = atof(argv[4]);
    Fm = atof(argv[5]); e = atof(argv[6]); b = atof(argv[7]);
    double x[2] = {atof(argv[8]), 0.0}, k1[2], k2[2], k3[2], k4[2], tmp[2];
    double h = 2.0 * M_PI / W / 64.0, t = 0.0;
    struct timespec a, z;
    clock_gettime(CLOCK_MONOTONIC, &a);
    /* The step times as geardyn computes them: t_{k+1} = (k+1) h, the step
     * t_{k+1} - t_k (equal to h up to round-off), stages at t_k + hh/2. */
    for (long k = 0; k < steps; k++) {
        double t_next = (k + 1) * h, hh = t_next - t, half = 0.5 * hh;
        rhs(t, x, k1);
        for (int i = 0; i < 2; i++) tmp[i] = x[i] + half * k1[i];
        rhs(t + half, tmp, k2);
        for (int i = 0; i < 2; i++) tmp[i] = x[i] + half * k2[i];
        rhs(t + half, tmp, k3);
        for (int i = 0; i < 2; i++) tmp[i] = x[i] + hh * k3[i];
        rhs(t_next, tmp, k4);
        for (int i = 0; i < 2; i++) x[i] += hh / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        t = t_next;
    }
    clock_gettime(CLOCK_MONOTONIC, &z);
    double secs = (z.tv_sec - a.tv_sec) + 1e-9 * (z.tv_nsec - a.tv_nsec);
    printf("C rk4: %ld steps, %.2f ns/step, final x = %.16e %.16e\n", steps, 1e9 * secs / steps, x[0], x[1]);
    return 0;
}
