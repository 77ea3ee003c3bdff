<?xml version="1.0"?>
<!--
  X-31A-class canard-delta stand-in for ftma (JSBSim aircraft format).

  THIS IS NOT AN X-31A MODEL. No public X-31 aerodynamic database, inertia data or control-law
  description exists (see shared/reference/aircraft-data.md). This file is an openly labelled
  surrogate with the X-31A's public geometry, weight and engine rating, aerodynamics re-referenced
  from NASA's public F-16 tables, and a fly-by-wire law of the X-31's published KIND (pitch-rate /
  AoA command with an AoA limiter, roll-rate command). Written for ftma; no JSBSim aircraft,
  engine or system file was copied (JSBSim files were only read to learn the XML format).

  Public data used (aircraft-data.md section 1):
    span 23.8 ft (7.26 m), wing area 226.3 ft2 (21.02 m2), empty weight 11,410 lb (5,175 kg),
    engine 1 x F404-GE-400 (about 10,700 lbf dry, 16,000 lbf with afterburner), canard-delta layout.
  ASSUMPTIONS (not data):
    - mean aerodynamic chord 12.3 ft (often quoted, unverified);
    - mid-fuel weight 14,200 lb = 11,410 empty + 230 pilot + 2,560 fuel (of an assumed 4,100 lb
      internal capacity);
    - inertias Ixx 3,600, Iyy 26,500, Izz 28,000 slug ft2 (Roskam-style estimate at 14,000 lb,
      +-30 %), Ixz = 0 (no estimate available);
    - CG at 27 % MAC, aerodynamic moment reference (AERORP) at 35 % MAC (the NESC F-16 tables'
      moment reference centre); with the re-referenced tables this gives a small positive static
      margin for the bare airframe: 6.5 % MAC for alpha 0-5 deg, between 1.4 % and 11 % over
      alpha -10..30 deg (it varies because the F-16 Cm table is not smooth). The real X-31A was
      statically unstable; here the FCS adds most of the pitch stiffness (alpha feedback), so
      the closed loop behaves like a stiff, quick FBW fighter while the bare airframe stays
      flyable.
    - Fuel tanks sit at the CG and the empty-weight CG is placed so that empty + pilot is at the
      CG, so fuel burn does not move the CG. The base inertias below are the targets minus the
      pilot point mass's contribution (2623 slug ft2 in Iyy and Izz).
    - No thrust vectoring: the thruster is fixed along the body x axis through the CG (the
      task stays at low alpha, where the X-31's paddles are not needed). No landing-gear drag.

  Sign conventions:
    - fcs/elevator-cmd-norm (stick): + = push = nose down, as in every JSBSim aircraft.
    - fcs/canard-pos-deg / fcs/canard-pos-rad: + = canard leading edge UP = NOSE-UP moment and
      upward lift. fcs/elevator-pos-rad is written as MINUS the canard angle, i.e. an
      "equivalent elevator" whose + sign means nose-down like a tail's trailing-edge-down
      elevator, so that cross-aircraft consumers of fcs/elevator-pos-rad keep JSBSim's sign.
    - fcs/pitch-trim-cmd-norm: + = nose down (canard LE down); it is what the trim solves for.
    - fcs/aileron-cmd-norm: + = roll right. fcs/x31/flaperon-diff-deg: + = right roll
      (right flaperon trailing edge up). fcs/rudder-cmd-norm and fcs/x31/rudder-deg: + =
      trailing edge left = nose LEFT (JSBSim's and the NESC F-16 tables' sign).
    - fcs/throttle-cmd-norm 0..1 -> fcs/throttle-pos-norm 0..2 (engine augmethod 2): 0.5 is
      military (max dry) power, above 0.5 the afterburner blends in up to full at 1.0 (the same
      convention as the F-16).
-->
<fdm_config name="X-31A-class canard-delta (ftma surrogate)" version="2.0" release="BETA">
 <fileheader>
  <author> ftma project </author>
  <filecreationdate> 2025-01-01 </filecreationdate>
  <version> 1 </version>
  <description> X-31A-class canard-delta surrogate: public X-31A geometry/weight/engine, NESC F-16 aerodynamic tables re-referenced, FBW pitch-rate/AoA and roll-rate command laws. </description>
  <reference refID="NASA/TM-2015-218675" author="Jackson et al." title="Assessment of Flight Simulation Software (NESC check cases), F-16 DAVE-ML models" date="2015"/>
  <reference refID="NASA TP-1538" author="Nguyen et al." title="Simulator study of stall/post-stall characteristics of a fighter airplane with relaxed longitudinal static stability" date="1979"/>
  <reference refID="ISBN 0-471-37145-9" author="Stevens and Lewis" title="Aircraft Control and Simulation, 2nd ed." date="2003"/>
 </fileheader>

 <metrics>
  <!-- public: wing area 226.3 ft2, span 23.8 ft; ASSUMED: MAC 12.3 ft -->
  <wingarea unit="FT2"> 226.3 </wingarea>
  <wingspan unit="FT"> 23.8 </wingspan>
  <chord unit="FT"> 12.3 </chord>
  <!-- moment reference = 35 % of the assumed MAC (MAC leading edge assumed at x = 290 in) -->
  <location name="AERORP" unit="IN">
   <x> 341.66 </x> <y> 0 </y> <z> 0 </z>
  </location>
  <location name="EYEPOINT" unit="IN">
   <x> 100.00 </x> <y> 0 </y> <z> 30 </z>
  </location>
  <location name="VRP" unit="IN">
   <x> 329.85 </x> <y> 0 </y> <z> 0 </z>
  </location>
 </metrics>

 <mass_balance>
  <!-- targets Ixx 3,600 / Iyy 26,500 / Izz 28,000 slug ft2 (assumed, see header) minus the pilot -->
  <ixx unit="SLUG*FT2"> 3600 </ixx>
  <iyy unit="SLUG*FT2"> 23877 </iyy>
  <izz unit="SLUG*FT2"> 25377 </izz>
  <ixy unit="SLUG*FT2"> 0 </ixy>
  <ixz unit="SLUG*FT2"> 0 </ixz>
  <iyz unit="SLUG*FT2"> 0 </iyz>
  <!-- public empty weight 11,410 lb; its CG placed so that empty + pilot sits at 27 % MAC -->
  <emptywt unit="LBS"> 11410 </emptywt>
  <location name="CG" unit="IN">
   <x> 334.49 </x> <y> 0 </y> <z> 0 </z>
  </location>
  <pointmass name="Pilot">
   <weight unit="LBS"> 230 </weight>
   <location unit="IN"> <x> 100.00 </x> <y> 0 </y> <z> 0 </z> </location>
  </pointmass>
 </mass_balance>

 <!-- Flight is airborne only; JSBSim needs the element. Three retractable gear contacts
      (positions assumed), far from the ground at the task altitudes. -->
 <ground_reactions>
  <contact type="BOGEY" name="NOSE_LG">
   <location unit="IN"> <x> 150 </x> <y> 0 </y> <z> -70 </z> </location>
   <static_friction> 0.8 </static_friction>
   <dynamic_friction> 0.5 </dynamic_friction>
   <rolling_friction> 0.02 </rolling_friction>
   <spring_coeff unit="LBS/FT"> 15000 </spring_coeff>
   <damping_coeff unit="LBS/FT/SEC"> 4000 </damping_coeff>
   <max_steer unit="DEG"> 60 </max_steer>
   <brake_group> NONE </brake_group>
   <retractable> 1 </retractable>
  </contact>
  <contact type="BOGEY" name="LEFT_MLG">
   <location unit="IN"> <x> 360 </x> <y> -60 </y> <z> -70 </z> </location>
   <static_friction> 0.8 </static_friction>
   <dynamic_friction> 0.5 </dynamic_friction>
   <rolling_friction> 0.02 </rolling_friction>
   <spring_coeff unit="LBS/FT"> 35000 </spring_coeff>
   <damping_coeff unit="LBS/FT/SEC"> 7000 </damping_coeff>
   <max_steer unit="DEG"> 0 </max_steer>
   <brake_group> LEFT </brake_group>
   <retractable> 1 </retractable>
  </contact>
  <contact type="BOGEY" name="RIGHT_MLG">
   <location unit="IN"> <x> 360 </x> <y> 60 </y> <z> -70 </z> </location>
   <static_friction> 0.8 </static_friction>
   <dynamic_friction> 0.5 </dynamic_friction>
   <rolling_friction> 0.02 </rolling_friction>
   <spring_coeff unit="LBS/FT"> 35000 </spring_coeff>
   <damping_coeff unit="LBS/FT/SEC"> 7000 </damping_coeff>
   <max_steer unit="DEG"> 0 </max_steer>
   <brake_group> RIGHT </brake_group>
   <retractable> 1 </retractable>
  </contact>
 </ground_reactions>

 <propulsion>
  <engine file="F404-GE-400">
   <feed>0</feed>
   <feed>1</feed>
   <thruster file="direct">
    <!-- fixed nozzle on the body x axis through the CG height: no thrust pitching moment -->
    <location unit="IN"> <x> 500 </x> <y> 0 </y> <z> 0 </z> </location>
    <orient unit="DEG"> <roll> 0 </roll> <pitch> 0 </pitch> <yaw> 0 </yaw> </orient>
   </thruster>
  </engine>
  <!-- ASSUMED: 4,100 lb internal fuel in two tanks at the CG, 2,560 lb loaded (mid fuel) -->
  <tank type="FUEL">
   <location unit="IN"> <x> 329.85 </x> <y> 0 </y> <z> 0 </z> </location>
   <capacity unit="LBS"> 2050 </capacity>
   <contents unit="LBS"> 1280 </contents>
  </tank>
  <tank type="FUEL">
   <location unit="IN"> <x> 329.85 </x> <y> 0 </y> <z> 0 </z> </location>
   <capacity unit="LBS"> 2050 </capacity>
   <contents unit="LBS"> 1280 </contents>
  </tank>
 </propulsion>

 <flight_control name="X-31A-class FBW (ftma surrogate)">
  <!--
    Design notes (all gains are this file's own design, not X-31 data):
    PITCH: pitch-rate / AoA command, proportional (no integrators, so a trim is a clean fixed
      point that JSBSim's and ftma's trims both find):
        canard = -24*pitch_trim - 0.69*alpha                                 (static part)
               + lag20( 0.69*alpha_cmd + 0.25*(q_cmd - q) + AoA limiter )     (dynamic part)
        alpha_cmd = -45 deg x stick, q_cmd = -15 deg/s x stick (stick = elevator-cmd-norm)
        AoA limiter: -3 deg canard per deg of alpha above 25 deg, and +3 per deg below -8 deg.
      The alpha gain 0.69 deg/deg roughly doubles the bare airframe's pitch stiffness; the q gain
      0.25 deg/(deg/s) sets the damping (designed for about 5 rad/s and 0.7 at 8,000 ft /
      M 0.6; measured with ftma 5.8 rad/s and 0.79, docs/aircraft.md). lag20 = first-order
      actuator/filter, 20 rad/s, on the dynamic part only (the static part carries the trim,
      and stick, q and the limiter are zero there).
      Canard travel -24..+20 deg (LE down..LE up); the NESC tables end at +-24 deg.
    ROLL: roll-rate command (body axis; the X-31's wind-axis roll and beta command are not
      modelled): p_cmd = 200 deg/s x aileron-cmd-norm,
        flaperon_diff = 3.0 deg/(rad/s) x p_cmd + 1.5 deg/(rad/s) x (p_cmd - p), within +-20 deg.
    YAW: rudder = 30 deg x rudder-cmd-norm + yaw damper 20 deg/(rad/s) x washout(r, 1 s).
    THROTTLE: throttle-pos-norm = 2 x throttle-cmd-norm (0..2, see header).
  -->
  <channel name="Pitch">
   <pure_gain name="fcs/x31/stick-pitch">
    <input>fcs/elevator-cmd-norm</input>
    <gain>1.0</gain>
    <clipto> <min>-1</min> <max>1</max> </clipto>
   </pure_gain>
   <pure_gain name="fcs/x31/q-cmd-dps">
    <input>fcs/x31/stick-pitch</input>
    <gain>-15.0</gain>
   </pure_gain>
   <pure_gain name="fcs/x31/alpha-cmd-deg">
    <input>fcs/x31/stick-pitch</input>
    <gain>-45.0</gain>
   </pure_gain>
   <pure_gain name="fcs/x31/q-dps">
    <input>velocities/q-aero-rad_sec</input>
    <gain>57.29578</gain>
   </pure_gain>
   <summer name="fcs/x31/q-error-dps">
    <input>fcs/x31/q-cmd-dps</input>
    <input>-fcs/x31/q-dps</input>
   </summer>
   <fcs_function name="fcs/x31/aoa-limiter-deg">
    <function>
     <sum>
      <product> <value>-3.0</value> <max> <value>0</value> <difference> <property>aero/alpha-deg</property> <value>25</value> </difference> </max> </product>
      <product> <value>-3.0</value> <min> <value>0</value> <sum> <property>aero/alpha-deg</property> <value>8</value> </sum> </min> </product>
     </sum>
    </function>
   </fcs_function>
   <fcs_function name="fcs/x31/pitch-dynamic-deg">
    <function>
     <sum>
      <product> <value>0.69</value> <property>fcs/x31/alpha-cmd-deg</property> </product>
      <product> <value>0.25</value> <property>fcs/x31/q-error-dps</property> </product>
      <property>fcs/x31/aoa-limiter-deg</property>
     </sum>
    </function>
   </fcs_function>
   <lag_filter name="fcs/x31/pitch-actuator-deg">
    <input>fcs/x31/pitch-dynamic-deg</input>
    <c1>20</c1>
   </lag_filter>
   <fcs_function name="fcs/x31/pitch-static-deg">
    <function>
     <sum>
      <product> <value>-24.0</value> <property>fcs/pitch-trim-cmd-norm</property> </product>
      <product> <value>-0.69</value> <property>aero/alpha-deg</property> </product>
     </sum>
    </function>
   </fcs_function>
   <summer name="fcs/canard-pos-deg">
    <input>fcs/x31/pitch-static-deg</input>
    <input>fcs/x31/pitch-actuator-deg</input>
    <clipto> <min>-24</min> <max>20</max> </clipto>
   </summer>
   <pure_gain name="fcs/canard-pos-rad">
    <input>fcs/canard-pos-deg</input>
    <gain>0.01745329</gain>
   </pure_gain>
   <!-- the NESC tables' elevator breakpoint for a canard angle: el = -canard (re-signed) -->
   <pure_gain name="fcs/x31/el-equiv-deg">
    <input>fcs/canard-pos-deg</input>
    <gain>-1.0</gain>
   </pure_gain>
   <pure_gain name="fcs/x31/elevator-equiv-rad">
    <input>fcs/canard-pos-deg</input>
    <gain>-0.01745329</gain>
    <output>fcs/elevator-pos-rad</output>
   </pure_gain>
  </channel>

  <channel name="Roll">
   <pure_gain name="fcs/x31/p-cmd-rps">
    <input>fcs/aileron-cmd-norm</input>
    <gain>3.4907</gain>
    <clipto> <min>-3.4907</min> <max>3.4907</max> </clipto>
   </pure_gain>
   <summer name="fcs/x31/p-error-rps">
    <input>fcs/x31/p-cmd-rps</input>
    <input>-velocities/p-aero-rad_sec</input>
   </summer>
   <fcs_function name="fcs/x31/flaperon-diff-deg">
    <function>
     <sum>
      <product> <value>3.0</value> <property>fcs/x31/p-cmd-rps</property> </product>
      <product> <value>1.5</value> <property>fcs/x31/p-error-rps</property> </product>
     </sum>
    </function>
    <clipto> <min>-20</min> <max>20</max> </clipto>
   </fcs_function>
  </channel>

  <channel name="Yaw">
   <washout_filter name="fcs/x31/r-washout">
    <input>velocities/r-aero-rad_sec</input>
    <c1>1.0</c1>
   </washout_filter>
   <fcs_function name="fcs/x31/rudder-deg">
    <function>
     <sum>
      <product> <value>30</value> <property>fcs/rudder-cmd-norm</property> </product>
      <product> <value>20.0</value> <property>fcs/x31/r-washout</property> </product>
     </sum>
    </function>
    <clipto> <min>-30</min> <max>30</max> </clipto>
   </fcs_function>
  </channel>

  <channel name="Throttle">
   <pure_gain name="fcs/x31/throttle">
    <input>fcs/throttle-cmd-norm</input>
    <gain>2</gain>
    <clipto> <min>0</min> <max>2</max> </clipto>
    <output>fcs/throttle-pos-norm</output>
   </pure_gain>
  </channel>
 </flight_control>

 <!--
   AERODYNAMICS. Every table below is a NESC F-16 table copied from
   shared/data/nesc-f16/F16_aero.dml (NASA/TM-2015-218675 check-case model; Stevens &amp; Lewis
   after NASA TP-1538; moment reference 35 % MAC; body axes). Tables were transposed so that rows
   are alpha (deg) and columns the DML's first breakpoint (elevator deg or beta deg); no value was
   changed. Re-referencing to the X-31 geometry:
     - coefficients are non-dimensional and are applied with the X-31 S = 226.3 ft2, b = 23.8 ft,
       cbar = 12.3 ft; rate terms use aero/ci2vel = cbar/2V and aero/bi2vel = b/2V exactly as the
       DML's cq2v and b2v;
     - the moment reference (AERORP) is put at 35 % of the X-31 MAC, as in the source, and JSBSim /
       ftma transfer the forces to the CG (27 % MAC);
     - body-axis CX, CZ are turned into lift and drag: CL = CX sin(a) - CZ cos(a),
       CD = -CX cos(a) - CZ sin(a) (beta is neglected in this transform);
     - ASSUMED corrections, each a multiplier or an increment named below:
         k_N(M)    normal-force factor on the basic CZ(alpha) table: 0.80 for the X-31's lower aspect
                   ratio (A = 2.5 against 3.0; DATCOM lift-slope ratio about 0.8 at M 0.6) times a
                   DATCOM-style compressibility factor relative to the low-speed data;
         dCD_M(M)  wave-drag increment above M 0.8 (estimate);
         dSM(M)    aft shift of the aerodynamic centre at transonic speed (fraction of MAC, estimate),
                   applied as dCm = dSM * CZ (nose-down for positive lift);
     - CANARD instead of horizontal tail: the F-16 tail term is re-signed and re-scaled.
       The canard angle d_c (+ = LE up) enters the DML's elevator breakpoint as el = -d_c
       (fcs/x31/el-equiv-deg), so the CX(alpha, el) and Cm(alpha, el) increments of a
       trailing-edge-up tail become those of a leading-edge-up canard (nose-up for + d_c). The
       pitching-moment increment is scaled by 0.7 (canard plus the symmetric flaperons, which the
       X-31 also uses for pitch, lumped into one effector; the F-16 tail is larger relative to its
       wing): Cm = 0.3 Cm(alpha, 0) + 0.7 Cm(alpha, el).
       The DML's tail lift term -0.19 el/25 changes sign for a canard (a LE-up canard lifts UP while
       it pitches nose up) and is scaled by 0.5 for the canard's smaller area ratio
       (about 0.11 S against the F-16 tail's 0.21 S): CZ += -0.5 x 0.19 x d_c/25.
     - Lateral-directional terms are the NESC ones unchanged; the DML aileron (+ = left roll) is
       -flaperon-diff, the DML rudder (+ = TE left) is fcs/x31/rudder-deg.
   Validity: alpha -10..45 deg (table range; held at the end values beyond), beta -30..30 deg,
   Mach 0..2 through the assumed Mach corrections (the source data are low-speed).
 -->
 <aerodynamics>
  <function name="aero/x31/k-normal">
   <description>k_N(M): 0.8 aspect-ratio factor x compressibility factor (assumed)</description>
   <table>
    <independentVar lookup="row">velocities/mach</independentVar>
    <tableData>
        0.00     0.800
        0.30     0.810
        0.60     0.840
        0.80     0.880
        0.90     0.910
        1.00     0.940
        1.20     0.880
        1.50     0.760
        2.00     0.640
    </tableData>
   </table>
  </function>
  <function name="aero/x31/cx">
   <description>body axial force coefficient (+ forward): NESC CX(alpha, el) + cbar/2V q CXq(alpha)</description>
   <sum>
    <table name="CX_table_NESC">
     <independentVar lookup="row">aero/alpha-deg</independentVar>
     <independentVar lookup="column">fcs/x31/el-equiv-deg</independentVar>
     <tableData>
                -24.00   -12.00     0.00    12.00    24.00
       -10.00   -0.099   -0.048   -0.022   -0.040   -0.083
        -5.00   -0.081   -0.038   -0.020   -0.038   -0.073
         0.00   -0.081   -0.040   -0.021   -0.039   -0.076
         5.00   -0.063   -0.021   -0.004   -0.025   -0.072
        10.00   -0.025    0.016    0.032    0.006   -0.046
        15.00    0.044    0.083    0.094    0.062    0.012
        20.00    0.097    0.127    0.128    0.087    0.024
        25.00    0.113    0.137    0.130    0.085    0.025
        30.00    0.145    0.162    0.154    0.100    0.043
        35.00    0.167    0.177    0.161    0.110    0.053
        40.00    0.174    0.179    0.155    0.104    0.047
        45.00    0.166    0.167    0.138    0.091    0.040
     </tableData>
    </table>
    <product>
     <property>aero/ci2vel</property>
     <property>velocities/q-aero-rad_sec</property>
     <table name="CXq_table_NESC">
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
        -10.00    -0.267
         -5.00    -0.110
          0.00     0.308
          5.00     1.340
         10.00     2.080
         15.00     2.910
         20.00     2.760
         25.00     2.050
         30.00     1.500
         35.00     1.490
         40.00     1.830
         45.00     1.210
      </tableData>
     </table>
    </product>
   </sum>
  </function>
  <function name="aero/x31/cz">
   <description>body normal force coefficient (+ down): k_N(M) CZ0(alpha) (1 - beta^2) - 0.5 x 0.19 d_c/25 + cbar/2V q CZq(alpha)</description>
   <sum>
    <product>
     <property>aero/x31/k-normal</property>
     <table name="CZ0_table_NESC">
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
        -10.00     0.770
         -5.00     0.241
          0.00    -0.100
          5.00    -0.416
         10.00    -0.731
         15.00    -1.053
         20.00    -1.366
         25.00    -1.646
         30.00    -1.917
         35.00    -2.120
         40.00    -2.248
         45.00    -2.229
      </tableData>
     </table>
     <difference>
      <value>1.0</value>
      <pow> <property>aero/beta-rad</property> <value>2</value> </pow>
     </difference>
    </product>
    <product>
     <value>-0.0038</value>
     <property>fcs/canard-pos-deg</property>
    </product>
    <product>
     <property>aero/ci2vel</property>
     <property>velocities/q-aero-rad_sec</property>
     <table name="CZq_table_NESC">
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
        -10.00    -8.800
         -5.00   -25.800
          0.00   -28.900
          5.00   -31.400
         10.00   -31.200
         15.00   -30.700
         20.00   -27.700
         25.00   -28.200
         30.00   -29.000
         35.00   -29.800
         40.00   -38.300
         45.00   -35.300
      </tableData>
     </table>
    </product>
   </sum>
  </function>

  <axis name="LIFT">
   <function name="aero/x31/lift-lbs">
    <description>L = qbar S (CX sin(alpha) - CZ cos(alpha))</description>
    <product>
     <property>aero/qbar-psf</property>
     <property>metrics/Sw-sqft</property>
     <difference>
      <product> <property>aero/x31/cx</property> <sin><property>aero/alpha-rad</property></sin> </product>
      <product> <property>aero/x31/cz</property> <cos><property>aero/alpha-rad</property></cos> </product>
     </difference>
    </product>
   </function>
  </axis>

  <axis name="DRAG">
   <function name="aero/x31/drag-lbs">
    <description>D = qbar S (-CX cos(alpha) - CZ sin(alpha) + dCD_M(M))</description>
    <product>
     <property>aero/qbar-psf</property>
     <property>metrics/Sw-sqft</property>
     <sum>
      <product> <value>-1</value> <property>aero/x31/cx</property> <cos><property>aero/alpha-rad</property></cos> </product>
      <product> <value>-1</value> <property>aero/x31/cz</property> <sin><property>aero/alpha-rad</property></sin> </product>
      <table name="dCD_M_assumed_wave_drag">
       <independentVar lookup="row">velocities/mach</independentVar>
       <tableData>
           0.00     0.000
           0.80     0.000
           0.85     0.001
           0.90     0.004
           0.95     0.012
           1.00     0.025
           1.10     0.035
           1.30     0.034
           1.50     0.032
           2.00     0.028
       </tableData>
      </table>
     </sum>
    </product>
   </function>
  </axis>

  <axis name="SIDE">
   <function name="aero/x31/side-lbs">
    <description>Y = qbar S (-0.02 beta_deg + 0.021 ail/20 + 0.086 rdr/30 + b/2V (CYp p + CYr r)), NESC CY0 and CYp, CYr; ail = -flaperon-diff</description>
    <product>
     <property>aero/qbar-psf</property>
     <property>metrics/Sw-sqft</property>
     <sum>
      <product> <value>-0.02</value> <property>aero/beta-deg</property> </product>
      <product> <value>-0.00105</value> <property>fcs/x31/flaperon-diff-deg</property> </product>
      <product> <value>0.0028667</value> <property>fcs/x31/rudder-deg</property> </product>
      <product>
       <property>aero/bi2vel</property>
       <sum>
        <product> <property>velocities/p-aero-rad_sec</property>
         <table name="CYp_table_NESC">
          <independentVar lookup="row">aero/alpha-deg</independentVar>
          <tableData>
            -10.00    -0.108
             -5.00    -0.108
              0.00    -0.188
              5.00     0.110
             10.00     0.258
             15.00     0.226
             20.00     0.344
             25.00     0.362
             30.00     0.611
             35.00     0.529
             40.00     0.298
             45.00    -0.227
          </tableData>
         </table>
        </product>
        <product> <property>velocities/r-aero-rad_sec</property>
         <table name="CYr_table_NESC">
          <independentVar lookup="row">aero/alpha-deg</independentVar>
          <tableData>
            -10.00     0.882
             -5.00     0.852
              0.00     0.876
              5.00     0.958
             10.00     0.962
             15.00     0.974
             20.00     0.819
             25.00     0.483
             30.00     0.590
             35.00     1.210
             40.00    -0.493
             45.00    -1.040
          </tableData>
         </table>
        </product>
       </sum>
      </product>
     </sum>
    </product>
   </function>
  </axis>

  <axis name="ROLL">
   <function name="aero/x31/roll-lbsft">
    <description>L = qbar S b (sign(beta) Cl0(|beta|, alpha) + dlda ail/20 + dldr rdr/30 + b/2V (Clp p + Clr r)), NESC tables; ail = -flaperon-diff</description>
    <product>
     <property>aero/qbar-psf</property>
     <property>metrics/Sw-sqft</property>
     <property>metrics/bw-ft</property>
     <sum>
      <product>
       <sign><property>aero/beta-deg</property></sign>
       <table name="Cl0_table_NESC">
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <independentVar lookup="column">aero/mag-beta-deg</independentVar>
        <tableData>
                     0.00     5.00    10.00    15.00    20.00    25.00    30.00
          -10.00    0.000   -0.001   -0.003   -0.001    0.000    0.007    0.009
           -5.00    0.000   -0.004   -0.009   -0.010   -0.010   -0.010   -0.011
            0.00    0.000   -0.008   -0.017   -0.020   -0.022   -0.023   -0.023
            5.00    0.000   -0.012   -0.024   -0.030   -0.034   -0.034   -0.037
           10.00    0.000   -0.016   -0.030   -0.039   -0.047   -0.049   -0.050
           15.00    0.000   -0.022   -0.041   -0.054   -0.060   -0.063   -0.068
           20.00    0.000   -0.022   -0.045   -0.057   -0.069   -0.081   -0.089
           25.00    0.000   -0.021   -0.040   -0.054   -0.067   -0.079   -0.088
           30.00    0.000   -0.015   -0.016   -0.023   -0.033   -0.060   -0.091
           35.00    0.000   -0.008   -0.002   -0.006   -0.036   -0.058   -0.076
           40.00    0.000   -0.013   -0.010   -0.014   -0.035   -0.062   -0.077
           45.00    0.000   -0.015   -0.019   -0.027   -0.035   -0.059   -0.076
        </tableData>
       </table>
      </product>
      <product>
       <value>-0.05</value>
       <property>fcs/x31/flaperon-diff-deg</property>
       <table name="dlda_table_NESC">
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <independentVar lookup="column">aero/beta-deg</independentVar>
        <tableData>
                   -30.00   -20.00   -10.00     0.00    10.00    20.00    30.00
          -10.00   -0.041   -0.041   -0.042   -0.040   -0.043   -0.044   -0.043
           -5.00   -0.052   -0.053   -0.053   -0.052   -0.049   -0.048   -0.049
            0.00   -0.053   -0.053   -0.052   -0.051   -0.048   -0.048   -0.047
            5.00   -0.056   -0.053   -0.051   -0.052   -0.049   -0.047   -0.045
           10.00   -0.050   -0.050   -0.049   -0.048   -0.043   -0.042   -0.042
           15.00   -0.056   -0.051   -0.049   -0.048   -0.042   -0.041   -0.037
           20.00   -0.082   -0.066   -0.043   -0.042   -0.042   -0.020   -0.003
           25.00   -0.059   -0.043   -0.035   -0.037   -0.036   -0.028   -0.013
           30.00   -0.042   -0.038   -0.026   -0.031   -0.025   -0.013   -0.010
           35.00   -0.038   -0.027   -0.016   -0.026   -0.021   -0.014   -0.003
           40.00   -0.027   -0.023   -0.018   -0.017   -0.016   -0.011   -0.007
           45.00   -0.017   -0.016   -0.014   -0.012   -0.011   -0.010   -0.008
        </tableData>
       </table>
      </product>
      <product>
       <value>0.0333333</value>
       <property>fcs/x31/rudder-deg</property>
       <table name="dldr_table_NESC">
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <independentVar lookup="column">aero/beta-deg</independentVar>
        <tableData>
                   -30.00   -20.00   -10.00     0.00    10.00    20.00    30.00
          -10.00    0.005    0.007    0.013    0.018    0.015    0.021    0.023
           -5.00    0.017    0.016    0.013    0.015    0.014    0.011    0.010
            0.00    0.014    0.014    0.011    0.015    0.013    0.010    0.011
            5.00    0.010    0.014    0.012    0.014    0.013    0.011    0.011
           10.00   -0.005    0.013    0.011    0.014    0.012    0.010    0.011
           15.00    0.009    0.009    0.009    0.014    0.011    0.009    0.010
           20.00    0.019    0.012    0.008    0.014    0.011    0.008    0.008
           25.00    0.005    0.005    0.005    0.015    0.010    0.010    0.010
           30.00    0.000    0.000    0.000    0.013    0.008    0.006    0.006
           35.00   -0.005    0.004    0.005    0.011    0.008    0.005    0.014
           40.00   -0.011    0.009    0.003    0.006    0.007    0.000    0.020
           45.00    0.008    0.007    0.005    0.001    0.003    0.001    0.000
        </tableData>
       </table>
      </product>
      <product>
       <property>aero/bi2vel</property>
       <sum>
        <product> <property>velocities/p-aero-rad_sec</property>
         <table name="Clp_table_NESC">
          <independentVar lookup="row">aero/alpha-deg</independentVar>
          <tableData>
            -10.00    -0.360
             -5.00    -0.359
              0.00    -0.443
              5.00    -0.420
             10.00    -0.383
             15.00    -0.375
             20.00    -0.329
             25.00    -0.294
             30.00    -0.230
             35.00    -0.210
             40.00    -0.120
             45.00    -0.100
          </tableData>
         </table>
        </product>
        <product> <property>velocities/r-aero-rad_sec</property>
         <table name="Clr_table_NESC">
          <independentVar lookup="row">aero/alpha-deg</independentVar>
          <tableData>
            -10.00    -0.126
             -5.00    -0.026
              0.00     0.063
              5.00     0.113
             10.00     0.208
             15.00     0.230
             20.00     0.319
             25.00     0.437
             30.00     0.680
             35.00     0.100
             40.00     0.447
             45.00    -0.330
          </tableData>
         </table>
        </product>
       </sum>
      </product>
     </sum>
    </product>
   </function>
  </axis>

  <axis name="PITCH">
   <function name="aero/x31/pitch-lbsft">
    <description>M = qbar S cbar (0.3 Cm(alpha, 0) + 0.7 Cm(alpha, el = -d_c) + cbar/2V q Cmq(alpha) + dSM(M) CZ), NESC tables about 35 % MAC</description>
    <product>
     <property>aero/qbar-psf</property>
     <property>metrics/Sw-sqft</property>
     <property>metrics/cbarw-ft</property>
     <sum>
      <product>
       <value>0.3</value>
       <table name="Cm0_table_el_0_column_NESC">
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <tableData>
          -10.00    -0.046
           -5.00    -0.020
            0.00    -0.009
            5.00    -0.005
           10.00    -0.006
           15.00     0.010
           20.00     0.006
           25.00    -0.001
           30.00     0.014
           35.00     0.000
           40.00    -0.013
           45.00     0.032
        </tableData>
       </table>
      </product>
      <product>
       <value>0.7</value>
       <table name="Cm0_table_NESC">
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <independentVar lookup="column">fcs/x31/el-equiv-deg</independentVar>
        <tableData>
                   -24.00   -12.00     0.00    12.00    24.00
          -10.00    0.205    0.081   -0.046   -0.174   -0.259
           -5.00    0.168    0.077   -0.020   -0.145   -0.202
            0.00    0.186    0.107   -0.009   -0.121   -0.184
            5.00    0.196    0.110   -0.005   -0.127   -0.193
           10.00    0.213    0.110   -0.006   -0.129   -0.199
           15.00    0.251    0.141    0.010   -0.102   -0.150
           20.00    0.245    0.127    0.006   -0.097   -0.160
           25.00    0.238    0.119   -0.001   -0.113   -0.167
           30.00    0.252    0.133    0.014   -0.087   -0.104
           35.00    0.231    0.108    0.000   -0.084   -0.076
           40.00    0.198    0.081   -0.013   -0.069   -0.041
           45.00    0.192    0.093    0.032   -0.006   -0.005
        </tableData>
       </table>
      </product>
      <product>
       <property>aero/ci2vel</property>
       <property>velocities/q-aero-rad_sec</property>
       <table name="Cmq_table_NESC">
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <tableData>
          -10.00    -7.210
           -5.00    -5.400
            0.00    -5.230
            5.00    -5.260
           10.00    -6.110
           15.00    -6.640
           20.00    -5.690
           25.00    -6.000
           30.00    -6.200
           35.00    -6.400
           40.00    -6.600
           45.00    -6.000
        </tableData>
       </table>
      </product>
      <product>
       <property>aero/x31/cz</property>
       <table name="dSM_M_assumed_aft_shift_of_the_aerodynamic_centre">
        <independentVar lookup="row">velocities/mach</independentVar>
        <tableData>
            0.00     0.000
            0.80     0.000
            0.90     0.020
            1.00     0.060
            1.20     0.100
            2.00     0.100
        </tableData>
       </table>
      </product>
     </sum>
    </product>
   </function>
  </axis>

  <axis name="YAW">
   <function name="aero/x31/yaw-lbsft">
    <description>N = qbar S b (sign(beta) Cn0(|beta|, alpha) + dnda ail/20 + dndr rdr/30 + b/2V (Cnp p + Cnr r)), NESC tables; ail = -flaperon-diff</description>
    <product>
     <property>aero/qbar-psf</property>
     <property>metrics/Sw-sqft</property>
     <property>metrics/bw-ft</property>
     <sum>
      <product>
       <sign><property>aero/beta-deg</property></sign>
       <table name="Cn0_table_NESC">
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <independentVar lookup="column">aero/mag-beta-deg</independentVar>
        <tableData>
                     0.00     5.00    10.00    15.00    20.00    25.00    30.00
          -10.00    0.000    0.018    0.038    0.056    0.064    0.074    0.079
           -5.00    0.000    0.019    0.042    0.057    0.077    0.086    0.090
            0.00    0.000    0.018    0.042    0.059    0.076    0.093    0.106
            5.00    0.000    0.019    0.042    0.058    0.074    0.089    0.106
           10.00    0.000    0.019    0.043    0.058    0.073    0.080    0.096
           15.00    0.000    0.018    0.039    0.053    0.057    0.062    0.080
           20.00    0.000    0.013    0.030    0.032    0.029    0.049    0.068
           25.00    0.000    0.007    0.017    0.012    0.007    0.022    0.030
           30.00    0.000    0.004    0.004    0.002    0.012    0.028    0.064
           35.00    0.000   -0.014   -0.035   -0.046   -0.034   -0.012    0.015
           40.00    0.000   -0.017   -0.047   -0.071   -0.065   -0.002    0.011
           45.00    0.000   -0.033   -0.057   -0.073   -0.041   -0.013   -0.001
        </tableData>
       </table>
      </product>
      <product>
       <value>-0.05</value>
       <property>fcs/x31/flaperon-diff-deg</property>
       <table name="dnda_table_NESC">
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <independentVar lookup="column">aero/beta-deg</independentVar>
        <tableData>
                   -30.00   -20.00   -10.00     0.00    10.00    20.00    30.00
          -10.00    0.001    0.002   -0.006   -0.011   -0.015   -0.024   -0.022
           -5.00   -0.027   -0.014   -0.008   -0.011   -0.015   -0.010    0.002
            0.00   -0.017   -0.016   -0.006   -0.010   -0.014   -0.004   -0.003
            5.00   -0.013   -0.016   -0.006   -0.009   -0.012   -0.002   -0.005
           10.00   -0.012   -0.014   -0.005   -0.008   -0.011   -0.001   -0.003
           15.00   -0.016   -0.019   -0.008   -0.006   -0.008    0.003   -0.001
           20.00    0.001   -0.021   -0.005    0.000   -0.002    0.014   -0.009
           25.00    0.017    0.002    0.007    0.004    0.002    0.006   -0.009
           30.00    0.011    0.012    0.004    0.007    0.006   -0.001   -0.001
           35.00    0.017    0.016    0.007    0.010    0.012    0.004    0.003
           40.00    0.008    0.015    0.006    0.004    0.011    0.004   -0.002
           45.00    0.016    0.011    0.006    0.010    0.011    0.006    0.001
        </tableData>
       </table>
      </product>
      <product>
       <value>0.0333333</value>
       <property>fcs/x31/rudder-deg</property>
       <table name="dndr_table_NESC">
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <independentVar lookup="column">aero/beta-deg</independentVar>
        <tableData>
                   -30.00   -20.00   -10.00     0.00    10.00    20.00    30.00
          -10.00   -0.018   -0.028   -0.037   -0.048   -0.043   -0.052   -0.062
           -5.00   -0.052   -0.051   -0.041   -0.045   -0.044   -0.034   -0.034
            0.00   -0.052   -0.043   -0.038   -0.045   -0.041   -0.036   -0.027
            5.00   -0.052   -0.046   -0.040   -0.045   -0.041   -0.036   -0.028
           10.00   -0.054   -0.045   -0.040   -0.044   -0.040   -0.035   -0.027
           15.00   -0.049   -0.049   -0.038   -0.045   -0.038   -0.028   -0.027
           20.00   -0.059   -0.057   -0.037   -0.047   -0.034   -0.024   -0.023
           25.00   -0.051   -0.052   -0.030   -0.048   -0.035   -0.023   -0.023
           30.00   -0.030   -0.030   -0.027   -0.049   -0.035   -0.020   -0.019
           35.00   -0.037   -0.033   -0.024   -0.045   -0.029   -0.016   -0.009
           40.00   -0.026   -0.030   -0.019   -0.033   -0.022   -0.010   -0.025
           45.00   -0.013   -0.008   -0.013   -0.016   -0.009   -0.014   -0.010
        </tableData>
       </table>
      </product>
      <product>
       <property>aero/bi2vel</property>
       <sum>
        <product> <property>velocities/p-aero-rad_sec</property>
         <table name="Cnp_table_NESC">
          <independentVar lookup="row">aero/alpha-deg</independentVar>
          <tableData>
            -10.00     0.061
             -5.00     0.052
              0.00     0.052
              5.00    -0.012
             10.00    -0.013
             15.00    -0.024
             20.00     0.050
             25.00     0.150
             30.00     0.130
             35.00     0.158
             40.00     0.240
             45.00     0.150
          </tableData>
         </table>
        </product>
        <product> <property>velocities/r-aero-rad_sec</property>
         <table name="Cnr_table_NESC">
          <independentVar lookup="row">aero/alpha-deg</independentVar>
          <tableData>
            -10.00    -0.380
             -5.00    -0.363
              0.00    -0.378
              5.00    -0.386
             10.00    -0.370
             15.00    -0.453
             20.00    -0.550
             25.00    -0.582
             30.00    -0.595
             35.00    -0.637
             40.00    -1.020
             45.00    -0.840
          </tableData>
         </table>
        </product>
       </sum>
      </product>
     </sum>
    </product>
   </function>
  </axis>
 </aerodynamics>
</fdm_config>
