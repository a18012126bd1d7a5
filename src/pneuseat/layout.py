"""Index layout of the arrays the compiled kernel reads and writes.

* ``x`` — the continuous state. The first ``N_DYN`` entries are integrated under error control; the rest are
  bookkeeping quadratures (cumulative air mass and energy flows) integrated alongside.
* ``d`` — the discrete state, changed only at events: friction mode, controller on/off, current mass, held command.
* ``P`` — the flat, already-validated parameter record (scalars, then the valve table, then an excitation table).
* ``aux`` — signals computed by the right-hand side for output and events.

Integer constants are compile-time constants for numba; nothing here is mutable.
"""

# --- continuous state x ---
X_Y = 0      # y - y0: seat height relative to the equilibrium ride height, m
X_V = 1      # dy/dt, m/s
X_P = 2      # chamber pressure p (absolute), Pa
X_T = 3      # chamber temperature T, K
X_CI = 4     # first controller state (PID: integral of the error; skyhook, self-tuning: accelerometer filter;
#              LQR: observer estimate of y - y0)
X_CF = 5     # second controller state (PID: pressure low-pass; skyhook, self-tuning: the absolute-velocity
#              estimate; LQR: observer estimate of dy/dt)
X_CUSH = 6   # operator's (biodynamic: contact mass's) displacement on the seat cushion from its static position, m
X_CUSHV = 7  # its velocity, m/s
X_BODY = 8   # moving body mass m1 relative to the seat-contact mass m0, from its static position (biodynamic), m
X_BODYV = 9  # its velocity, m/s
X_C2 = 10    # third controller state (LQR: observer estimate of p - p_eq; self-tuning: its mass estimate, held
#              between samples, so that output samples carry it)
X_C3 = 11    # fourth controller state (LQR: observer estimate of T - T_eq)
X_LEVF = 12  # levelling loop: the measured ride height y - y0, low-passed, m
X_LEVI = 13  # levelling loop of a pressure PID: integral of the ride-height error y_ref - y_f, m s
X_UV = 14    # valve spool position as the command it follows, minus u_closed (first- or second-order valve), V
X_UVD = 15   # its rate, V/s (second-order valve)
N_DYN = 16
X_MIN = 16   # cumulative air mass into the chamber, kg
X_MOUT = 17  # cumulative air mass out of the chamber, kg
X_HIN = 18   # cumulative enthalpy carried in, c_p * integral(M_in T_up), J
X_HOUT = 19  # cumulative enthalpy carried out, J
X_W = 20     # work done by the air on the piston, integral(p dV), J
X_Q = 21     # heat into the air, J
X_HC = 22    # integral of d2q/dt2 cos(w t) dt (sine excitation: first-harmonic quadrature), m/s
X_HS = 23    # integral of d2q/dt2 sin(w t) dt, m/s
X_QQ = 24    # integral of (d2q/dt2)^2 dt, m^2/s^3
X_YI = 25    # integral of (y - y0) dt, m s
N_X = 26

# --- discrete state d ---
D_MODE = 0   # friction mode: 0 stick, +1 slip extending, -1 slip retracting (literal eq 10: always 2);
#              NaN at the start of a run: the integrator chooses it from the initial state
D_ON = 1     # 1 when the controller is on
D_MASS = 2   # current operator mass, kg
D_UHELD = 3  # held command of a sampled controller, V
D_NEXT = 4   # next sample time of a sampled controller, s (NaN: at the first instant the controller is on)
D_VSEG = 5   # valve region of a continuous controller: segment j of the valve table, VSEG_LOW/VSEG_HIGH when the
#              command is saturated, VSEG_NONE when not tracked (valve shut, sampled or literal-friction runs)
# held measurements of a sampled controller (noise included), read by its command and filters between samples
D_MY = 6     # stroke sensor: y - y0, m
D_MV = 7     # relative velocity dy/dt, m/s
D_MYDD = 8   # relative acceleration d2y/dt2, m/s^2
D_MP = 9     # pressure transducer: p (absolute), Pa
D_MA = 10    # accelerometer under the cushion: absolute seat-frame acceleration, m/s^2
D_NSAMP = 11  # controller samples taken (indexes the pre-sampled sensor noise)
# self-tuning regulator: recursive least-squares estimates and the pole-placement gains computed from them
D_MHAT = 12  # estimated suspended mass, kg
D_PM = 13    # its RLS covariance, kg^2 (per (m/s^2)^2 of regressor: see control/selftuning.py)
D_TH1 = 14   # pressure model dp_k = th1 (u_{k-1} - u_closed) + th2 (y_k - y_{k-1}): th1, Pa/V (identified)
D_TH2 = 15   # th2, Pa/m (from the measured pressure: the air spring's coefficient)
D_PC = 16    # th1's RLS covariance
D_RLS = 17   # scratch of the RLS updates (the regressor and the gain vector, one entry each), 17 .. 18
D_PPREV = 20  # measured pressure at the previous sample, Pa
D_YPREV = 21  # measured y - y0 at the previous sample, m
D_UPREV = 22  # command applied since the previous sample, V
D_KY = 23    # pole-placement gains: on y - y_ref, V/m
D_KV = 24    # on the absolute-velocity estimate, V s/m
D_KPP = 25   # on p - p_eq(m_hat), V/Pa
D_PEQH = 26  # pressure that carries the estimated mass at the reference height, Pa
N_D = 27
#: The discrete state kept at output samples: its first N_D_OUT entries (what the signals read); the rest is
#: controller memory (held measurements, identification), needed only while integrating.
N_D_OUT = 6
VSEG_NONE, VSEG_LOW = -2.0, -1.0  # VSEG_HIGH is n - 1 for an n-point table
MODE_LITERAL = 2.0

# --- auxiliary signals ---
A_U = 0          # valve command u, V
A_F = 1          # total actuator force along the cylinder, N
A_FT = 2         # seal friction F_T, N
A_MDOT_IN = 3    # air mass flow into the chamber, kg/s
A_MDOT_OUT = 4   # air mass flow out of the chamber, kg/s
A_QACC = 5       # operator acceleration d2q/dt2 at the seat surface (biodynamic: of the contact mass m0), m/s^2
A_YACC = 6       # relative acceleration d2y/dt2, m/s^2
A_Z = 7          # floor displacement, m
A_ZVEL = 8       # floor velocity, m/s
A_ZACC = 9       # floor acceleration, m/s^2
A_S = 10         # cylinder length, m
A_VOL = 11       # chamber volume, m^3
A_FSTOP = 12     # end-stop force, N
A_CONTACT = 13   # 1 while a bumper is touched
A_FHOLD = 14     # seal friction that would hold the piston (d2y/dt2 = 0), N
A_FFS = 15       # static friction force F_FS (eq 11), N
A_SDOT = 16      # ds/dt, m/s
A_MDOT_SUP = 17  # signed flow into the chamber through the supply port, kg/s
A_MDOT_EXH = 18  # signed flow into the chamber through the exhaust port, kg/s
A_URAW = 19      # controller output before saturation, V
A_FSEAT = 20     # vertical force of the mechanism on the seat, N
A_YACC_BREAK = 21  # d2y/dt2 the seat would have sliding the way the holding force points (breakaway test), m/s^2
A_SINWT = 22     # sin(w t) of a sine excitation (shared with the first-harmonic quadratures)
A_COSWT = 23     # cos(w t)
A_FRAMEACC = 24  # absolute acceleration of the seat frame (= operator's without a cushion), m/s^2
A_FCUSH = 25     # cushion force on the operator above the static weight, N
A_BODYACC = 26   # absolute acceleration of the moving body mass m1 (= A_QACC unless biodynamic), m/s^2
A_MHAT = 27      # self-tuning regulator's estimated mass, kg (other controllers: the nominal seat.mass)
A_UV = 28        # valve spool position (= the applied command without valve dynamics), V
N_AUX = 29

# --- parameter record P (scalars; tables follow from index N_P) ---
(P_KIND, P_L, P_MU, P_FSIGN_LITERAL, P_AREA, P_SMIN, P_SMAX, P_VDEAD, P_VISC, P_BLEN, P_BK, P_BB, P_SPRING,
 P_KAPPA, P_R, P_PATM, P_TATM, P_P0, P_T0, P_HWALL, P_TWALL, P_LAMBDA, P_PHI, P_UCLOSED, P_UMIN, P_UMAX,
 P_LAMRATIO, P_VALVE_N, P_OFF_U, P_OFF_SUP, P_OFF_EXH, P_FRIC_LITERAL, P_FFS0, P_KPS, P_FC0, P_KPC, P_DVS,
 P_TAUSTICK, P_Y0, P_PEQ, P_CTRL, P_KP, P_KI, P_KD, P_TAUD, P_TAW, P_PSET, P_K1, P_K2, P_K3, P_KLEVEL, P_YREF,
 P_TS, P_EXC_KIND, P_EXC_Z, P_EXC_W, P_EXC_RAMP, P_EXC_N, P_EXC_T0, P_EXC_DT, P_OFF_EXC, P_MASS, P_MASS2,
 P_TSTEP, P_ONAT, P_GACC, P_BCRIT, P_PSIC, P_PSILAM, P_CUSHION, P_MFRAME, P_KCUSH, P_CCUSH, P_BFRAC, P_BW0,
 P_BZETA, P_NOISE_Y, P_NOISE_V, P_NOISE_A, P_NOISE_P, P_NOISE_SEED, P_VDYN, P_VW, P_VZETA, P_LEV_ON, P_LEV_TAU,
 P_LEV_KU, P_LEV_KP, P_SKY_C, P_SKY_WH, P_OFF_CTRL, P_STR_W, P_STR_ZETA, P_STR_ALPHA, P_STR_LAMM, P_STR_LAMP,
 P_STR_ADAPT, P_STR_AN, P_STR_CV, P_STR_MMIN, P_STR_MMAX, P_STR_TH1MIN, P_STR_M0, P_STR_TH10, P_STR_TH20,
 P_STR_SPRING0, P_SKY_KY, P_SKY_KPI, P_SKY_FP, P_LEV_KI) = range(110)
N_P = 110
# P_CUSHION: 1 when the operator sits on a cushion (cushion and biodynamic models); P_BFRAC: m1/(m0 + m1) of the
# biodynamic operator (0 otherwise: no moving body mass); P_BW0: its natural angular frequency, rad/s; P_BZETA:
# its damping ratio

# P_NOISE_*: standard deviations of the sensor noise on stroke (m), relative velocity (m/s), accelerations
# (m/s^2) and pressure (Pa); P_NOISE_SEED its seed. P_VDYN: valve dynamics 0 none, 1 first order, 2 second
# order, corner P_VW (rad/s), damping P_VZETA. P_LEV_*: levelling loop on/off, low-pass time constant (s), gain
# on the command (V/m) or on a PID's set-point (Pa/(m s)). P_SKY_*: skyhook damping (N s/m), the high-pass corner of
# its velocity estimate (rad/s), its ride-height stiffness (N/m), its pressure-loop gain (V/Pa) and the pressure
# per vertical seat force at the ride height (n/A, Pa/N). P_OFF_CTRL: start of the LQR table (observer A, B, L and gain K).
# P_STR_*: self-tuning regulator: desired natural angular frequency (rad/s), damping ratio, real pole (rad/s),
# forgetting factors of the mass and pressure identifications, adaptation on/off, A/n and c_v/n^2 at the ride
# height, mass bounds (kg), lowest valve-gain estimate (Pa/V per sample), the nominal model the identification
# starts from (mass, kg; valve gain, Pa/V per sample; air-spring coefficient, Pa/m) and the relief spring's force
# at the reference height (N).

#: Size of the LQR table at P[P_OFF_CTRL]: observer A (4 x 4), B (4), L (4 x 2), gain K (4), and the pressure
#: deviation that holds the seat at a raised reference, per metre.
N_CTRL_TABLE = 33

# controller codes
CTRL_PASSIVE, CTRL_PID, CTRL_PDD2, CTRL_SKYHOOK, CTRL_SELFTUNING, CTRL_LQR = 0, 1, 2, 3, 4, 5
# excitation codes
EXC_NONE, EXC_SINE, EXC_TABLE, EXC_CONST, EXC_SPLINE = 0, 1, 2, 3, 4
