#!/usr/bin/env bash
# Nothing a user gives is ignored (issue 8): every option of every command, given a
# non-default value, changes the output or is refused; and the same option in a case file
# means exactly what it means on the command line (identical output and exit code).
#
# The table below drives it, one row per (command, option):
#   COMMAND  OPTION  VALUE  EXPECT  [BASE ARGS...]
# VALUE "-" marks a flag (--json on the command line, "json = true" in the case file);
# @T@ is the test directory. EXPECT is one of
#   change   exit 0, and stdout + every file written differ from the same run without it
#   stderr   exit 0, and the messages on stderr differ (e.g. receptance --peaks)
#   usage    exit 1 (refused as a usage error)          fail   exit 2 (refused at run time)
#   same     exit 0 and the output unchanged: only for options documented not to change any
#            result, only how it is computed (batch --jobs, --threads: results bit-identical)
# BASE ARGS replace the command's base arguments (BASE_<command> below) for this row, in both
# the run without the option and the run with it. Every run is in a fresh directory, so an
# option that writes a file (--out, --save) changes what is captured. The coverage check at the
# end fails if `wrsim COMMAND --help` lists an option that has no row: a new option must come
# with its row. Shared model and track options are tested on params and harmonic (one code
# path, cli/model.c, builds the model of every simulating command).
set -u
W=$(realpath "$1"); SRC="$2"
. "$(dirname "$0")/clilib.sh"
export WRSIM_GNUPLOT=none OMP_NUM_THREADS=1

F="--df 10 --fs 40960"
declare -A BASE=(
  [params]=""
  [harmonic]="--freq 180"
  [sweep]="--fmin 200 --fmax 250"
  [contact]="--points 5"
  [receptance]="--track continuous --points 20"
  [fit]="--points 50"
  [roughness]="--spectrum corrugated $F"
  [random]="--spectrum corrugated $F"
  [study]="--spectra corrugated --loads 25kN $F"
  [flat]="--speed 20"
  [reproduce]="--figures fig12 --realisations 1 --quick --out r"
  [emission]="--speed 80km/h"
  [impact]="--flat 50mm --speed 20 --tail 0.02"
  [threshold]="--quantity loss-of-contact --over amplitude --freq 200 --tol 1e-3 --scan-points 3"
  [batch]="$T/cases.csv --out b --command harmonic"
  [decay]="--fmin 1000 --fmax 1250"
)
# options tested only through params and harmonic (see the header)
SHARED_TRACK="rail beam rail-loss-factor supports pad-stiffness pad-loss-factor pad-damping sleeper-mass
ballast-stiffness ballast-loss-factor ballast-damping sleeper-spacing position fit-method fit-num fit-den
fit-fmin fit-fmax fit-points rail-E rail-G rail-density rail-area rail-I rail-shear-coefficient
rail-mass rail-damping pad-stiffness-per-support pad-damping-per-support sleeper-mass-per-support
ballast-stiffness-per-support ballast-damping-per-support n-supports support-damping"

# inputs some rows read
"$W" roughness --spectrum corrugated $F --duration 0.5 --out "$T/rs.csv" 2>/dev/null
python3 - "$T" <<'PY'
import math, sys
d = sys.argv[1]
with open(d + '/prof.csv', 'w') as f:  # a two-line profile, 1 m at 0.25 mm
    f.write('x_mm,a_um,b_um\n')
    f.writelines('%.2f,%.5f,%.5f\n' % (0.25 * i, 5 * math.sin(0.25 * i / 3.0), math.cos(0.25 * i / 0.7)) for i in range(4000))
with open(d + '/profj.csv', 'w') as f:  # the same with jittered positions
    f.write('x_mm,a_um\n')
    f.writelines('%.4f,%.5f\n' % (0.25 * i + (0.05 * math.sin(i) if 0 < i < 3999 else 0), math.sin(0.25 * i / 3.0)) for i in range(4000))
with open(d + '/rsj.csv', 'w') as f:  # a jittered distance series, 0.6 m at 0.1 mm
    f.write('x_m,roughness_um\n')
    f.writelines('%.7f,%.5f\n' % (1e-4 * i + (2e-5 * math.sin(i) if 0 < i < 5999 else 0), 10 * math.sin(2 * math.pi * 1e-4 * i / 0.02)) for i in range(6000))
PY
"$W" fit --track continuous --save "$T/fit.json" >/dev/null
printf 'freq\n180\n' >"$T/cases.csv"
printf 'f_Hz,modal_mass_kg,damping_ratio\n1000,100,0.01\n' >"$T/wheel_modes.csv"

TABLE=$(cat <<'EOF'
params load 50kN change
params wheel-mass 500 change
params hertz-constant 1e11 change
params contact linear change
params dt 5e-6 change
params track continuous change
params track @T@/fit.json change
params track-a 1800,1.26e7,7.87e9,3.93e12 change
params track-b 3.3e-6,1.87e-2,23.6,3.97e4 change
params json - change
params fit-den -3 usage --track continuous
harmonic freq 250 change
harmonic freq 0 usage
harmonic amp-scale 3 change
harmonic amplitude 1e-5 change
harmonic amplitude 1e-5 usage --freq 180 --amp-scale 2
harmonic wheels 2 usage
harmonic wheels 1 change
harmonic axle-spacing 2.5 usage
harmonic wheel-positions 0,2.5 usage
harmonic loads 30kN change
harmonic excite 1 change
harmonic excite 2 usage
harmonic speed 20 usage
harmonic wheel-modes @T@/no-such-modes.csv fail
harmonic suspension-stiffness 1e6 usage
harmonic suspension-damping 1e3 usage
harmonic bogie-mass 5000 usage
harmonic bogie-mass 5000 change --freq 180 --suspension-stiffness 1e6 --suspension-damping 1e4
random wheels 1 change --spectrum extreme --df 10 --fs 40960 --json
random loads 30kN change --spectrum extreme --df 10 --fs 40960
random rail-spectrum extreme usage --spectrum extreme --df 10 --fs 40960
random wheel-spectrum extreme usage --spectrum extreme --df 10 --fs 40960
random axle-spacing 2.5 usage --spectrum extreme --df 10 --fs 40960
random wheel-positions 0,2.5 usage --spectrum extreme --df 10 --fs 40960
random wheel-modes @T@/no-such-modes.csv fail --spectrum extreme --df 10 --fs 40960
random suspension-stiffness 1e6 usage --spectrum extreme --df 10 --fs 40960
random suspension-damping 1e3 usage --spectrum extreme --df 10 --fs 40960
random bogie-mass 5000 usage --spectrum extreme --df 10 --fs 40960
harmonic moving - usage
harmonic moving-split B usage
harmonic time-track modal usage
harmonic integrator exp change
harmonic integrator fast usage
random integrator fast usage --spectrum extreme --df 10 --fs 40960
sweep integrator fast usage
flat integrator fast usage
study integrator fast usage
harmonic method periodic change --freq 100 --amplitude 0 --track discrete --moving --speed 20
harmonic method periodic usage
harmonic method fast usage
random time-track modal usage --spectrum extreme --df 10 --fs 40960
sweep time-track modal usage
flat time-track modal usage
study time-track modal usage
random moving - usage --spectrum extreme --df 10 --fs 40960
random moving-split B usage --spectrum extreme --df 10 --fs 40960
random realisations 2 change --spectrum extreme --df 10 --fs 40960 --wheels 1 --json
sweep wheels 2 usage
sweep axle-spacing 2.5 usage
sweep wheel-positions 0,2.5 usage
sweep loads 30kN change
sweep excite 2 usage
sweep speed 20 usage
sweep moving - usage
sweep moving-split B usage
sweep wheel-modes @T@/no-such-modes.csv fail
sweep suspension-stiffness 1e6 usage
sweep suspension-damping 1e3 usage
sweep bogie-mass 5000 usage
flat wheels 2 usage
flat axle-spacing 2.5 usage
flat wheel-positions 0,2.5 usage
flat loads 30kN change
flat moving - usage
flat moving-split B usage
flat wheel-modes @T@/no-such-modes.csv fail
flat suspension-stiffness 1e6 usage
flat suspension-damping 1e3 usage
flat bogie-mass 5000 usage
study wheels 2 usage
study axle-spacing 2.5 usage
study wheel-positions 0,2.5 usage
study moving - usage
study moving-split B usage
study wheel-modes @T@/no-such-modes.csv fail
study suspension-stiffness 1e6 usage
study suspension-damping 1e3 usage
study bogie-mass 5000 usage
params wheels 2 usage
params axle-spacing 2.5 usage
params wheel-positions 0,2.5 change --track continuous
params loads 30kN change
params wheel-modes @T@/no-such-modes.csv fail
params suspension-stiffness 1e6 usage
params suspension-damping 1e3 usage
params bogie-mass 5000 change --suspension-stiffness 1e6 --suspension-damping 1e4
harmonic load 50kN change
harmonic load 25kN,50kN change
harmonic wheel-mass 500 change
harmonic hertz-constant 1e11 change
harmonic contact linear change
harmonic dt 5e-6 change
harmonic track continuous change
harmonic track-a 1800,1.26e7,7.87e9,3.93e12 change
harmonic track-b 3.3e-6,1.87e-2,23.6,3.97e4 change
harmonic steps-per-period 1024 change
harmonic tol 1e-10 change
harmonic t-max 0.05 fail
harmonic periods 3 change --freq 180 --out h.csv
harmonic periods 3 usage
harmonic out h.csv change
harmonic json - change
sweep fmin 160 change
sweep fmax 315 change
sweep per-octave 6 change
sweep amp-scale 3 change
sweep load 50kN change
sweep load 25kN,50kN change
sweep wheel-mass 500 change
sweep hertz-constant 1e11 change
sweep dt 5e-6 change
sweep track continuous change
sweep track-a 1800,1.26e7,7.87e9,3.93e12 change
sweep track-b 3.3e-6,1.87e-2,23.6,3.97e4 change
sweep steps-per-period 1024 change
sweep tol 1e-2 change
sweep t-max 0.025 fail
sweep out s.csv change
contact loads 30kN,60kN change
contact load 30kN change
contact hertz-constant 1e11 change
contact umax 1e-4 change
contact points 7 change
contact out c.csv change
receptance track discrete change
receptance track-a 1800,1.26e7,7.87e9,3.93e12 change --track mdof --points 20 --track-b 3.28e-6,1.87e-2,23.6,3.97e4
receptance track-b 3.3e-6,1.87e-2,23.6,3.97e4 change --track mdof --points 20 --track-a 1770,1.26e7,7.87e9,3.93e12
receptance fmin 30 change
decay track discrete change --fmin 1250 --fmax 1250 --points-per-band 1
decay track mdof usage
decay fmin 800 change
decay fmax 1600 change
decay step 0.1 change
decay max-distance 20 change
decay points-per-band 1 change
decay points-per-band 0 usage
decay out r.csv change
decay json - change
decay json - usage --fmin 1000 --fmax 1250 --out r.csv
decay pad-stiffness 1e9 change
decay position sleeper usage
receptance fmax 3000 change
receptance points 30 change
receptance thirds - usage
receptance thirds - usage --track continuous --points 400
receptance thirds - change --track continuous
receptance peaks - stderr --track continuous --points 20 --out r.csv
receptance out r.csv change
receptance transfer 2.5 change
receptance transfer 2.5 usage --track mdof --points 20
receptance wheel - change --points 20
receptance wheel-mass 500 change --wheel --points 20
receptance wheel-mass 500 usage
receptance wheel-modes @T@/wheel_modes.csv change --wheel --points 20
receptance wheel-modes @T@/wheel_modes.csv usage
receptance suspension-stiffness 1.2e6 change --wheel --points 20 --bogie-mass 1200
receptance suspension-damping 1e4 change --wheel --points 20 --suspension-stiffness 1.2e6 --bogie-mass 1200
receptance bogie-mass 1200 change --wheel --points 20 --suspension-stiffness 1.2e6
receptance bogie-mass 1200 usage --wheel --points 20
receptance effective - change --track discrete --points 20 --wheels 2 --axle-spacing 2.5
receptance effective - usage --track mdof --points 20 --wheels 2 --axle-spacing 2.5
receptance wheels 2 change --track discrete --points 20 --effective --axle-spacing 2.5
receptance wheels 2 usage --track discrete --points 20 --axle-spacing 2.5
receptance axle-spacing 1.8 change --track discrete --points 20 --effective --wheels 2
receptance axle-spacing 1.8 usage --track discrete --points 20 --wheels 2
receptance wheel-positions 0,1.8 change --track discrete --points 20 --effective
receptance wheel-positions 0,1.8 usage
receptance loads 1e4,5e4 change --track discrete --points 20 --effective --wheels 2 --axle-spacing 2.5
receptance loads 1e4,5e4 usage --track discrete --points 20 --wheels 2 --axle-spacing 2.5
receptance load 50kN change --track discrete --points 20 --effective --wheels 2 --axle-spacing 2.5
receptance load 50kN usage
receptance hertz-constant 5e10 change --track discrete --points 20 --effective --wheels 2 --axle-spacing 2.5
receptance hertz-constant 5e10 usage
receptance wheel-mass 500 change --track discrete --points 20 --effective --wheels 2 --axle-spacing 2.5
fit track discrete change --points 50 --den 6 --num 5
fit method vf change
fit num 2 change
fit den 3 change
fit fmin 30 change
fit fmax 4000 change
fit points 60 change
fit json - change
fit save f.json change
roughness spectrum extreme change --df 10 --fs 40960
roughness speed 50 change
roughness duration 0.05 change
roughness seed 2 change
roughness fs 81920 change
roughness df 5 change
roughness low-mode zero change --spectrum corrugated
roughness fmin 100 change
roughness fmax 4000 change
roughness bands - change
roughness out r.csv change
roughness analyse @T@/prof.csv change --out a.csv
roughness lambda-min 2mm change --analyse @T@/prof.csv
roughness lambda-max 20mm change --analyse @T@/prof.csv
roughness average level change --analyse @T@/prof.csv
roughness format cnossos change --analyse @T@/prof.csv
roughness resample - change --analyse @T@/profj.csv
roughness json - change --analyse @T@/prof.csv
random resample - change --roughness-file @T@/rsj.csv --speed 3 --transient 0.05 --welch-segment 0.1
random spectrum extreme change --df 10 --fs 40960
random roughness-file @T@/rs.csv change --load 25kN
random period 0.1 change --roughness-file @T@/rs.csv
random speed 50 change
random contact-filter hertz change
random duration 0.2 change
random seed 2 change
random seed 2 usage --roughness-file @T@/rs.csv
random realisations 2 change
random fs 81920 change
random df 5 change
random tol-dB 1e-4 change
random max-transient-periods 1 change
random transient 0.05 change --roughness-file @T@/rs.csv
random welch-segment 0.1 change --roughness-file @T@/rs.csv
random welch-segment 0.1 usage
random load 50kN change
random load 25kN,50kN change
random wheel-mass 500 change
random hertz-constant 1e11 change
random dt 5e-6 change
random track continuous change
random track-a 1800,1.26e7,7.87e9,3.93e12 change
random track-b 3.3e-6,1.87e-2,23.6,3.97e4 change
random json - change
random out d change
study loads 50kN change
study spectra extreme change --loads 25kN --df 10 --fs 40960
study seed 2 change
study realisations 2 change
study fs 81920 change
study df 5 change
study duration 0.2 change
study speed 50 change
study wheel-mass 500 change
study hertz-constant 1e11 change
study dt 5e-6 change
study track continuous change
study track-a 1800,1.26e7,7.87e9,3.93e12 change
study track-b 3.3e-6,1.87e-2,23.6,3.97e4 change
study out s change
flat length 0.03 change
flat rounded - change
flat depth 1e-4 change --speed 20 --rounded
flat depth 1e-4 usage
flat wheel-radius 0.5 change
flat speed 30 change
flat speeds 10,20 change --load 25kN
flat speeds 10,20 usage
flat tail 0.02 change --speed 20 --out f.csv
flat load 50kN change
flat wheel-mass 500 change
flat hertz-constant 1e11 change
flat contact linear change
flat dt 5e-6 change
flat track continuous change
flat track-a 1800,1.26e7,7.87e9,3.93e12 change
flat track-b 3.3e-6,1.87e-2,23.6,3.97e4 change
flat out f.csv change
flat json - change
reproduce out r2 change
reproduce quick - change --figures fig05 --out r
reproduce realisations 3 change --figures fig15 --quick --out r
reproduce realisations -1 usage --figures fig12 --quick --out r
reproduce seed 2 change
reproduce figures fig09 change --realisations 1 --quick --out r
emission speed 100km/h change
emission axles 2 change
emission wheel-roughness cnossos:1 change
emission rail-roughness cnossos:1 change
emission contact-filter cnossos:1 change
emission vehicle-transfer cnossos:1 change
emission track-transfer cnossos:1 change
emission impact cnossos:2 change
emission joint-density 2 change --speed 80km/h --impact cnossos:2
emission joint-density 2 usage
emission superstructure-transfer cnossos:1 change
emission bridge cnossos:1 change
emission flow 100 change
emission interp level change
emission nonlinear - change --speed 80km/h --realisations 1 --fs 20480 --df 5 --fmax 1000 --json
emission threshold 0.01 change --speed 80km/h --nonlinear --realisations 1 --fs 20480 --df 5 --fmax 1000 --json
emission threshold 0.01 usage
emission fmax 2000 change --speed 80km/h --nonlinear --realisations 1 --fs 20480 --df 5 --fmax 1000 --json
emission fmax 2000 usage
emission load 50kN change --speed 80km/h --nonlinear --realisations 1 --fs 20480 --df 5 --fmax 1000 --json
emission load 50kN usage
emission wheel-mass 500 change --speed 80km/h --nonlinear --realisations 1 --fs 20480 --df 5 --fmax 1000 --json
emission hertz-constant 1e11 change --speed 80km/h --nonlinear --realisations 1 --fs 20480 --df 5 --fmax 1000 --json
emission dt 5e-6 change --speed 80km/h --nonlinear --realisations 1 --fs 20480 --df 5 --fmax 1000 --json
emission track continuous change --speed 80km/h --nonlinear --realisations 1 --fs 20480 --df 5 --fmax 1000 --json
emission track continuous usage
emission track-a 1800,1.26e7,7.87e9,3.93e12 change --speed 80km/h --nonlinear --realisations 1 --fs 20480 --df 5 --fmax 1000 --json
emission track-b 3.3e-6,1.87e-2,23.6,3.97e4 change --speed 80km/h --nonlinear --realisations 1 --fs 20480 --df 5 --fmax 1000 --json
emission seed 2 change --speed 80km/h --nonlinear --realisations 1 --fs 20480 --df 5 --fmax 1000 --json
emission seed 2 usage
emission realisations 2 change --speed 80km/h --nonlinear --realisations 1 --fs 20480 --df 5 --fmax 1000 --json
emission fs 40960 change --speed 80km/h --nonlinear --realisations 1 --fs 20480 --df 5 --fmax 1000 --json
emission df 2.5 change --speed 80km/h --nonlinear --realisations 1 --fs 20480 --df 5 --fmax 1000 --json
emission out e.csv change
emission json - change
impact flat 30mm change
impact rounded - change
impact depth 1e-4 change --flat 50mm --speed 20 --tail 0.02 --rounded
impact depth 1e-4 usage
impact joint step:1mm change --joint step:2mm --speed 20 --tail 0.02
impact dip 1mm:0.6m change --joint step:2mm --speed 20 --tail 0.02
impact joint-density 2 change --joint step:2mm --speed 20 --tail 0.02
impact joint-density 2 usage
impact wheel-radius 0.5 change
impact wheel-radius 0.5 change --joint step:2mm --speed 20 --tail 0.02
impact speed 30 change
impact tail 0.05 change
impact contact-filter cnossos:6 change --flat 50mm --speed 20 --tail 0.02 --json
impact contact-filter cnossos:6 usage
impact load 50kN change
impact wheel-mass 500 change
impact hertz-constant 1e11 change
impact contact linear change
impact dt 5e-6 change
impact track continuous change
impact track-a 1800,1.26e7,7.87e9,3.93e12 change
impact track-b 3.3e-6,1.87e-2,23.6,3.97e4 change
impact out i.csv change
impact json - change
threshold quantity nl-difference change
threshold over load change
threshold level 5 change
threshold from 1e-5 change
threshold to 5e-4 change
threshold scan-points 5 change
threshold tol 0.05 change
threshold max-runs 4 fail
threshold freq 250 change
threshold wavelength 0.1 change --quantity loss-of-contact --over speed --wavelength 0.05 --amplitude 1e-4 --tol 1e-3 --scan-points 3
threshold amplitude 2e-4 change --quantity loss-of-contact --over speed --wavelength 0.05 --amplitude 1e-4 --tol 1e-3 --scan-points 3
threshold amplitude 1e-5 usage
threshold amp-scale 2 change --quantity loss-of-contact --over load --freq 200 --tol 1e-3 --scan-points 3
threshold spectrum extreme change --quantity loss-of-contact --over amplitude --spectrum corrugated --df 10 --fs 40960 --tol 1e-3 --scan-points 3
threshold speed 50 change --quantity loss-of-contact --over amplitude --spectrum corrugated --df 10 --fs 40960 --tol 1e-3 --scan-points 3
threshold speed 50 usage
threshold seed 2 change --quantity loss-of-contact --over amplitude --spectrum corrugated --df 10 --fs 40960 --tol 1e-3 --scan-points 3
threshold seed 2 usage
threshold fs 81920 change --quantity loss-of-contact --over amplitude --spectrum corrugated --df 10 --fs 40960 --tol 1e-3 --scan-points 3
threshold fs 81920 usage
threshold df 5 change --quantity loss-of-contact --over amplitude --spectrum corrugated --df 10 --fs 40960 --tol 1e-3 --scan-points 3
threshold df 5 usage
threshold load 50kN change
threshold wheel-mass 500 change
threshold hertz-constant 1e11 change
threshold contact linear change
threshold dt 3e-5 change --quantity loss-of-contact --over amplitude --freq 200 --tol 1e-6 --scan-points 3
threshold track continuous change
threshold track-a 1800,1.26e7,7.87e9,3.93e12 change
threshold track-b 3.3e-6,1.87e-2,23.6,3.97e4 change
threshold t-max 0.001 usage
threshold json - change
batch out b2 change
batch command harmonic change @T@/cases.csv --out b
batch jobs 2 same
batch threads 2 same
batch lanes off same
batch resume - usage
batch check - change
batch grid freq=180,300 change --out b --command harmonic
harmonic plot p.png change
sweep plot p.png change
contact plot p.png change
receptance plot p.png change
decay plot p.png change
fit plot p.png change
roughness plot p.png change
random plot p.png change
study plot p.png change
flat plot p.png change
emission plot p.png change
impact plot p.png change
threshold plot p.png change
batch table-out g.csv change --grid load=30kN,40kN
EOF
)

# The track options, as rows for each command that takes them (rows: OPTION VALUE; each
# command's base for the continuous and the discrete track).
TRACK_CONT="rail UIC60|beam euler|rail-loss-factor 0.05|supports 1|pad-stiffness 7e8|pad-loss-factor 0.3
pad-damping 1e4|sleeper-mass 200|ballast-stiffness 1e8|ballast-loss-factor 1.5|ballast-damping 1e4
rail-E 2.5e11|rail-G 9e10|rail-density 7000|rail-area 8e-3|rail-I 3.5e-5|rail-shear-coefficient 0.5
rail-mass 70|rail-damping 100|support-damping causal"
TRACK_FIT="fit-method vf|fit-num 2|fit-den 3|fit-fmin 30|fit-fmax 4000|fit-points 200"
TRACK_DISC="sleeper-spacing 0.65|position sleeper|pad-stiffness-per-support 2e8
pad-damping-per-support 1e3|sleeper-mass-per-support 200|ballast-stiffness-per-support 5e7
ballast-damping-per-support 6e4"
TRACK_FINITE="n-supports 101"
DFIT="--fit-points 40 --fit-den 6 --fit-num 5"
track_rows() { # COMMAND "OPTION VALUE|..." BASE...
  local cmd="$1" list="$2"; shift 2
  tr '|\n' '\n\n' <<<"$list" | while read -r o v; do [ -n "$o" ] && echo "$cmd $o $v change $*"; done
}
TABLE+=$'\n'$(
  track_rows params "$TRACK_CONT|$TRACK_FIT" --track continuous
  track_rows params "$TRACK_DISC" --track discrete $DFIT
  track_rows harmonic "$TRACK_CONT" --freq 180 --track continuous
  # a fit band where --fit-num 2 stays within the accuracy limits (3 dB rms; 5 kHz: 3.14 dB)
  track_rows harmonic "$TRACK_FIT" --freq 180 --track continuous --fit-fmax 2000
  track_rows harmonic "$TRACK_DISC" --freq 180 --track discrete $DFIT
  track_rows receptance "$TRACK_CONT" --track continuous --points 20
  track_rows receptance "$TRACK_DISC" --track discrete --points 20
  track_rows fit "$TRACK_CONT" --points 50
  track_rows fit "$TRACK_DISC" --track discrete --points 50 --den 6 --num 5
  track_rows params "$TRACK_FINITE" --track finite $DFIT
  track_rows harmonic "$TRACK_FINITE" --freq 180 --track finite $DFIT
  track_rows receptance "$TRACK_FINITE" --track finite --points 20
  track_rows fit "$TRACK_FINITE" --track finite --points 50 --den 6 --num 5
  echo "receptance grid lin change --track continuous --points 20"
  echo "receptance freqs 100,200 change --track continuous"
)

# run NAME ARGS...: in a fresh directory; capture stdout and every file written (except the
# report and figure images, and the wall time on reproduce's last line), and the exit code.
run() {
  local name="$1"; shift
  rm -rf "$T/run"; mkdir "$T/run"
  (cd "$T/run" && timeout 300 "$W" "$@" >"$T/stdout" 2>"$T/stderr"); local rc=$?
  { echo "exit $rc"; sed -E 's/; [0-9.]+ s$//' "$T/stdout"
    (cd "$T/run" && find . -type f ! -name 'report.*' ! -name figures.csv ! -name '*.png' \
       ! -name '*.svg' | LC_ALL=C sort | while read -r f; do echo "== $f"; cat "$f"; done); } >"$T/cap.$name"
  echo $rc >"$T/rc.$name"
  cp "$T/stderr" "$T/err.$name"
}

# Under the sanitizers (build-san) every 5th row runs: memory errors, not the table's logic,
# are what that pass adds, and the whole table takes too long there.
stride=1; [[ "$W" == *-san/* ]] && stride=5
rows=0
declare -A seen
while read -r cmd opt val expect rest; do
  [ -z "$cmd" ] && continue
  rows=$((rows+1)); seen["$cmd $opt"]=1
  # CLI_OPTIONS_ONLY="CMD ...": run only these commands' rows (while adding rows)
  [ -n "${CLI_OPTIONS_ONLY:-}" ] && [[ " $CLI_OPTIONS_ONLY " != *" $cmd "* ]] && continue
  [ $((rows % stride)) -eq 0 ] || continue
  val=${val//@T@/$T}; rest=${rest//@T@/$T}
  if [ -n "$rest" ]; then base=$rest; else base=${BASE[$cmd]}; fi
  if [ "$val" = - ]; then arg=(--"$opt"); ini="$opt = true"; else arg=(--"$opt" "$val"); ini="$opt = $val"; fi
  # the run without the option (cached per base), then with it: from the base without any
  # --OPT of its own, as the command line would override the case file
  key=$(printf '%s' "$cmd $base" | md5sum | cut -c1-16)
  if [ ! -e "$T/cap.ref.$key" ]; then run "ref.$key" "$cmd" $base; fi
  cp "$T/cap.ref.$key" "$T/cap.ref"
  b=($base); kept=()
  for ((i = 0; i < ${#b[@]}; i++)); do
    if [ "${b[i]}" = "--$opt" ]; then [ "$val" = - ] || i=$((i+1)); continue; fi
    kept+=("${b[i]}")
  done
  run cli "$cmd" "${kept[@]}" "${arg[@]}"
  printf '[%s]\n%s\n' "$cmd" "$ini" >"$T/case.ini"
  run case "$cmd" "${kept[@]}" --case "$T/case.ini"
  rc=$(cat "$T/rc.cli")
  what="$cmd $base --$opt $val"
  case "$expect" in
    change) [ "$rc" -eq 0 ] && ! cmp -s "$T/cap.ref" "$T/cap.cli" && ok \
              || bad "$what: exit $rc, output $(cmp -s "$T/cap.ref" "$T/cap.cli" && echo unchanged || echo changed): $(head -c 300 "$T/stderr")" ;;
    stderr) [ "$rc" -eq 0 ] && ! cmp -s "$T/err.ref.$key" "$T/err.cli" && ok || bad "$what: exit $rc, stderr unchanged" ;;
    same)   [ "$rc" -eq 0 ] && cmp -s "$T/cap.ref" "$T/cap.cli" && ok || bad "$what: exit $rc, output changed" ;;
    usage)  [ "$rc" -eq 1 ] && ok || bad "$what: exit $rc, expected 1 (refused)" ;;
    fail)   [ "$rc" -eq 2 ] && ok || bad "$what: exit $rc, expected 2" ;;
    *)      bad "table row '$cmd $opt': unknown expectation '$expect'" ;;
  esac
  cmp -s "$T/cap.cli" "$T/cap.case" && ok || bad "$what: the case file ('$ini') gives another result than the option"
done <<<"$TABLE"

# coverage: every option of every command has a row (shared track options: see the header)
for cmd in "${!BASE[@]}"; do
  for opt in $("$W" "$cmd" --help | grep -oE '^  --[a-zA-Z0-9-]+' | sed 's/^  --//'); do
    case "$opt" in case|help) continue ;; esac
    [ -n "${seen["$cmd $opt"]:-}" ] && continue
    if [[ " $(echo $SHARED_TRACK) " == *" $opt "* ]] && [ -n "${seen["params $opt"]:-}" ] && [ -n "${seen["harmonic $opt"]:-}" ]; then continue; fi
    bad "wrsim $cmd --$opt has no row in the option table"
  done
done
echo "$rows table rows"
finish
