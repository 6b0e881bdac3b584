#pragma once
// hstsim.batch: a campaign run as `hstsim batch` runs it (the same options, one reading of them:
// study::campaign_spec_of), its results.csv handed back as numpy arrays and its summary.json as
// a dict. The module links the campaign runner without the renderer: no plots.

#include <pybind11/pybind11.h>

namespace hstsim::python {

void bind_batch(pybind11::module_& m);

}  // namespace hstsim::python
