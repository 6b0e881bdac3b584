/* A law whose diagnostic declaration is wrong in the way BAD_DIAGNOSTICS selects (built once per
 * way, tests/plugins/CMakeLists.txt): hstsim must refuse it at load, naming the channel. */
#include <stddef.h>

#include "hstsim_controller.h"

static void* create(const char* config, int motors, double dt, double period, char* err, size_t n) {
  static int self;
  (void)config;
  (void)motors;
  (void)dt;
  (void)period;
  (void)err;
  (void)n;
  return &self;
}
static void destroy(void* self) { (void)self; }
static void step(void* self, const struct hstsim_controller_input* in, double* state, double* command) {
  (void)self;
  (void)in;
  (void)state;
  *command = 0.0;
}
static void diagnostics(void* self, const struct hstsim_controller_input* in, const double* state, double* out) {
  int i;
  (void)self;
  (void)in;
  (void)state;
  for (i = 0; i < 5; ++i) out[i] = 0.0;
}
#if BAD_DIAGNOSTICS == 1 /* an empty name */
static const char* const kNames[] = {"s", ""};
#define N 2
#elif BAD_DIAGNOSTICS == 2 /* not an identifier */
static const char* const kNames[] = {"s", "sat-term"};
#define N 2
#elif BAD_DIAGNOSTICS == 3 /* twice the same */
static const char* const kNames[] = {"s", "s"};
#define N 2
#elif BAD_DIAGNOSTICS == 4 /* the name of a trace column */
static const char* const kNames[] = {"nu0"};
#define N 1
#else /* more than HSTSIM_CONTROLLER_MAX_DIAGNOSTICS */
static const char* const kNames[] = {"a", "b", "c", "d", "e5"};
#define N 5
#endif
static const struct hstsim_controller kLaw = {
    HSTSIM_CONTROLLER_ABI_VERSION, "bad_diagnostics", HSTSIM_FORM_DISCRETE, HSTSIM_COMMAND_PER_MOTOR, 0, create, destroy, NULL,
    NULL, step, 0, NULL, NULL, N, kNames, diagnostics};
const struct hstsim_controller* hstsim_controller_v1(void) { return &kLaw; }
