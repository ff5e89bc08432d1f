/*
 * wrsim.h: the public API of libwrsim, the wheel/rail interaction simulator.
 * The only header the CLI includes. Each module has its own header under wrsim/.
 * Model: T.X. Wu and D.J. Thompson, ISVR Technical Memorandum 852 (2000); see docs/theory.md.
 */
#ifndef WRSIM_H
#define WRSIM_H

#include "wrsim/common.h"
#include "wrsim/atomic.h"
#include "wrsim/units.h"
#include "wrsim/lti.h"
#include "wrsim/contact.h"
#include "wrsim/bands.h"
#include "wrsim/roughness_input.h"
#include "wrsim/sim.h"
#include "wrsim/sim_batch.h"
#include "wrsim/harmonic.h"
/* module headers added by later modules go below this line */
#include "wrsim/track.h"
#include "wrsim/fit.h"
#include "wrsim/roughness_spectrum.h"
#include "wrsim/roughness.h"
#include "wrsim/spectrum.h"
#include "wrsim/defect.h"
#include "wrsim/random.h"
#include "wrsim/noise.h"
#include "wrsim/track_transfer.h"
#include "wrsim/periodic.h"
#include "wrsim/system.h"
#include "wrsim/fit_mimo.h"
#include "wrsim/threshold.h"
#include "wrsim/moving.h"
#include "wrsim/ring.h"
#include "wrsim/track_spec.h"
#include "wrsim/decay.h"
#include "wrsim/model.h"
#include "wrsim/threshold_study.h"
#include "wrsim/api.h"
#include "wrsim/repro.h"

#endif
