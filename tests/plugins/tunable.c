/* A discrete test law with one declared parameter, "force" (N, 0 .. 1000, default 10): its
 * per-motor command is that force, so that the trace's and the state's nu0 show the value in
 * use. Its set_param refuses 666, inside the declared range, to test a refusal by the law, and the
 * value of a config's "refuse" too (`{"refuse": 7}`), so that two runs of the law can disagree. */
#include <stdlib.h>
#include <string.h>

#include "hstsim_controller.h"

/* The instance: the force in use, and the config's refused value (666 when none). */
struct tunable {
  double force, refused;
};

static void* create(const char* config, int motors, double dt, double period, char* err, size_t n) {
  struct tunable* self = malloc(sizeof *self);
  const char* key = config ? strstr(config, "\"refuse\"") : NULL;
  const char* colon = key ? strchr(key, ':') : NULL;
  (void)motors;
  (void)dt;
  (void)period;
  (void)err;
  (void)n;
  if (self) {
    self->force = 10.0;
    self->refused = colon ? strtod(colon + 1, NULL) : 666.0;
  }
  return self;
}
static void destroy(void* self) { free(self); }
static void step(void* self, const struct hstsim_controller_input* in, double* state, double* command) {
  (void)in;
  (void)state;
  *command = ((const struct tunable*)self)->force;
}
static int set_param(void* self, int index, double value) {
  struct tunable* law = self;
  (void)index;
  if (value == 666.0 || value == law->refused) return 1;
  law->force = value;
  return 0;
}
static const struct hstsim_controller_param kParams[] = {{"force", 10.0, 0.0, 1000.0}};
static const struct hstsim_controller kLaw = {HSTSIM_CONTROLLER_ABI_VERSION, "tunable", HSTSIM_FORM_DISCRETE,
                                              HSTSIM_COMMAND_PER_MOTOR, 0, create, destroy, NULL, NULL, step,
                                              1, kParams, set_param, 0, NULL, NULL};
const struct hstsim_controller* hstsim_controller_v1(void) { return &kLaw; }
