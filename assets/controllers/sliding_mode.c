/* sliding_mode.c: a sliding-mode law with a boundary layer, in the discrete form (called every
 * controller.period, its command held in between), a law of another family than the paper's
 * adaptive backstepping. With the tracking errors e = x - xm, ev = v - xm' and the sliding
 * variable s = ev + lambda e, the total force is
 *
 *   F = M (xm'' - lambda ev + a0 + b0 v + c0 v^2) - M k sat(s / phi):
 *
 * the nominal train's equivalent control (M, a0, b0, c0: what the designer believes of the
 * mass and the resistance per unit mass, not the truth) and a switching term of gain k (m/s^2)
 * smoothed over the layer |s| < phi (m/s) to avoid chattering. It knows nothing of faults: a
 * failed motor shows as a lower effective gain, which the switching term must overcome.
 *
 * config (defaults in brackets): mass [4e5 kg], lambda [0.5 1/s], k [1 m/s^2], phi [0.1
 * m/s], a0 [0.00863 m/s^2], b0 [7.295e-6 1/s], c0 [1.12e-6 1/m]. */
#include <math.h>
#include <stdlib.h>

#include "config_numbers.h"
#include "hstsim_controller.h"

struct sliding_mode {
  double mass, lambda, k, phi, a0, b0, c0;
};

static void* sm_create(const char* config, int motors, double dt, double period, char* err, size_t err_size) {
  struct sliding_mode g = {4.0e5, 0.5, 1.0, 0.1, 0.00863, 7.295e-6, 1.12e-6};
  struct config_number table[] = {{"mass", &g.mass}, {"lambda", &g.lambda}, {"k", &g.k}, {"phi", &g.phi},
                                  {"a0", &g.a0},     {"b0", &g.b0},         {"c0", &g.c0}};
  struct sliding_mode* self;
  (void)motors;
  (void)dt;
  (void)period;
  if (config_numbers(config, table, 7, err, err_size)) return NULL;
  if (!(g.mass > 0 && g.lambda > 0 && g.k >= 0 && g.phi > 0)) {
    snprintf(err, err_size, "mass, lambda and phi must be > 0, k >= 0");
    return NULL;
  }
  self = malloc(sizeof *self);
  if (self) *self = g;
  return self;
}

static void sm_destroy(void* self) { free(self); }

/* The law's terms at one measurement: what step() commands and diagnostics() records. */
struct sm_terms {
  double s, sat, equivalent, switching;
};

static struct sm_terms sm_terms(const struct sliding_mode* g, const struct hstsim_controller_input* in) {
  struct sm_terms r;
  const double e = in->x - in->xm;
  const double ev = in->v - in->vm;
  const double resistance = g->a0 + g->b0 * in->v + g->c0 * in->v * in->v;
  r.s = ev + g->lambda * e;
  r.sat = fmax(-1.0, fmin(1.0, r.s / g->phi));
  r.equivalent = g->mass * (in->am - g->lambda * ev + resistance);
  r.switching = g->mass * g->k * r.sat;
  return r;
}

static void sm_step(void* self, const struct hstsim_controller_input* in, double* state, double* command) {
  const struct sm_terms r = sm_terms(self, in);
  (void)state;
  *command = r.equivalent - r.switching;
}

/* Diagnostic channels (trace columns diag_s, diag_sat, diag_equivalent): the sliding variable s
 * (m/s), sat(s / phi) (+-1 outside the boundary layer, where the law switches at full gain) and
 * the equivalent control (N), at the row's measurement. */
static void sm_diagnostics(void* self, const struct hstsim_controller_input* in, const double* state, double* out) {
  const struct sm_terms r = sm_terms(self, in);
  (void)state;
  out[0] = r.s;
  out[1] = r.sat;
  out[2] = r.equivalent;
}

static const char* const kDiagnostics[] = {"s", "sat", "equivalent"};

static const struct hstsim_controller kSlidingMode = {
    HSTSIM_CONTROLLER_ABI_VERSION, "sliding_mode", HSTSIM_FORM_DISCRETE, HSTSIM_COMMAND_TOTAL_FORCE, 0,
    sm_create, sm_destroy, NULL, NULL, sm_step, 0, NULL, NULL, 3, kDiagnostics, sm_diagnostics};

const struct hstsim_controller* hstsim_controller_v1(void) { return &kSlidingMode; }
