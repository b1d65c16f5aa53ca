#pragma once
// Saturation -> material laws (LD09 eq. 6 and sec. 3; docs/model.md
// and sec. 7). S is clamped to [0, 1] in the laws.
#include <algorithm>

#include "silt/core/types.h"

namespace silt {

struct SaturationLaw {
  Real cohesionDry, cohesionWet;  // Pa, same units as the cohesion they scale
  Real idealSaturation;           // S'
  Real mudViscosity;              // mu, Pa s, at full saturation
  // LD09's liquefaction: the friction falls to 0 from S' to full saturation.
  // With Terzaghi's effective stress (porous/pore_pressure.h) the pore
  // pressure weakens saturated sand instead, and the grains keep their friction.
  bool liquefies = true;

  // c(S): from c_dry at S = 0 up to c_wet at S', then down to 0 at S = 1 (LD09 eq. 6).
  Real cohesion(Real saturation) const {
    const Real s = std::clamp(saturation, Real(0), Real(1));
    if (s <= idealSaturation) return cohesionDry + (cohesionWet - cohesionDry) * s / idealSaturation;
    return cohesionWet * (1 - s) / (1 - idealSaturation);
  }
  // mu_f'(S) / mu_f: 1 up to S', then linearly to 0 at full saturation (liquefaction);
  // 1 throughout where the sand does not liquefy.
  Real frictionFactor(Real saturation) const {
    if (!liquefies) return Real(1);
    const Real s = std::clamp(saturation, Real(0), Real(1));
    return s <= idealSaturation ? Real(1) : (1 - s) / (1 - idealSaturation);
  }
  // mu'(S): 0 up to S', then linearly to mudViscosity at S = 1 (mud flows).
  Real mixtureViscosity(Real saturation) const {
    const Real s = std::clamp(saturation, Real(0), Real(1));
    return s <= idealSaturation ? Real(0) : mudViscosity * (s - idealSaturation) / (1 - idealSaturation);
  }
};

}  // namespace silt
