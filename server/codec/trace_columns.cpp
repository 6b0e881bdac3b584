#include "server/codec/trace_columns.hpp"

#include "engine/core/simulation.hpp"

namespace hstsim::codec {

TraceColumnInfo trace_column_info(int channel) {
  using L = LightSample;
  switch (channel) {
    case L::t: return {"s", "simulated time"};
    case L::x: return {"m", "position"};
    case L::v: return {"m/s", "speed"};
    case L::xm: return {"m", "reference position"};
    case L::vm: return {"m/s", "reference speed"};
    case L::e: return {"m", "tracking error x - xm"};
    case L::ev: return {"m/s", "speed error v - vm"};
    case L::F: return {"N", "total traction force"};
    case L::nu0: return {"N", "per-motor command"};
    case L::z2: return {"m/s", "second backstepping error"};
    case L::am: return {"m/s^2", "reference acceleration"};
    case L::mode: return {"", "active mode, from 1"};
    case L::healthy: return {"", "motors following their command (the truth)"};
    case L::healthy_est: return {"", "1/rho_knu_h: motors the controller believes healthy (NaN without failure compensation)"};
    case L::rho_h: return {"kg", "estimate of rho"};
    case L::rho_true: return {"kg", "true rho"};
    case L::lambda: return {"m/s^2", "disturbance bound in use (known, or its estimate)"};
    case L::v2: return {"", "Lyapunov function with the true parameters"};
    case L::dbar: return {"m/s^2", "disturbance per unit mass"};
    default:
      if (channel >= L::diag0) return {"", "diagnostic channel of the plugin law (in the law's own unit)"};
      return {"N", "failed-force estimate xi_k (constant first, then one per basis signal)"};
  }
}

}  // namespace hstsim::codec
