/* A test plugin built against an ABI version hstsim does not speak. */
#include <stddef.h>

#include "hstsim_controller.h"

static const struct hstsim_controller kLaw = {42, "wrong_abi", HSTSIM_FORM_CONTINUOUS,
                                              HSTSIM_COMMAND_TOTAL_FORCE, 0, NULL, NULL, NULL, NULL, NULL, 0, NULL, NULL, 0, NULL, NULL};
const struct hstsim_controller* hstsim_controller_v1(void) { return &kLaw; }
