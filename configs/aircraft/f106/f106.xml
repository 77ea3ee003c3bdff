<?xml version="1.0"?>
<!--
  F-106-class tailless-delta stand-in for ftma (JSBSim aircraft format).

  THIS IS NOT AN F-106 MODEL. No public F-106 simulation, aerodynamic database or JSBSim/DAVE-ML
  model exists (see shared/reference/aircraft-data.md section 2; the F-106B stability
  derivatives of Teper, NASA CR-96008, 1969, were not obtainable). This file is an openly labelled
  derivative build-up for a 60-degree tailless delta of the F-106's public size, weight and
  thrust, with a conventional (non-FBW) control system: stick -> elevons (15 deg of symmetric
  elevon per unit stick, assumed gearing) through a pitch damper, pedals -> rudder through a yaw
  damper. Written for ftma; no JSBSim aircraft, engine or system
  file was copied (JSBSim files were only read to learn the XML format).

  Public data used (aircraft-data.md section 2):
    span 38 ft 3.5 in (38.29 ft), wing area 64.83 m2 = 697.8 ft2 (zap16.com), 60 deg leading-edge
    sweep pure delta, NACA 0004-65 mod section, tailless with elevons and one fin/rudder,
    empty weight 24,420 lb (fighter-aircraft.com), engine J75-P-17 about 17,200 lbf dry /
    24,500 lbf with afterburner, conventional irreversible hydraulic controls with damper SAS.
  ESTIMATES / ASSUMPTIONS (not data):
    - planform: 60 deg LE sweep, straight trailing edge, S and b as above, which give root chord
      34.80 ft, tip chord 1.64 ft (taper 0.047), aspect ratio 2.10 and mean aerodynamic
      chord 23.25 ft (the reference page's estimate: about 23 ft), MAC leading edge 11.55 ft aft
      of the apex; apex assumed at x = 384 in (fuselage station);
    - weight 32,000 lb = 24,420 empty + 230 pilot + 7,350 fuel (capacity assumed 9,800 lb);
    - inertias Ixx 23,000, Iyy 150,000, Izz 170,000 slug ft2 (Roskam-style estimate at 32,000 lb,
      +-30 %; the measured values of AGARD Report 248 were not obtainable), Ixz = 0;
    - CG at 30 % MAC; the aerodynamic reference point is placed AT the CG, so the pitching-moment
      build-up below is about the CG and includes the static margin explicitly; tanks at the CG
      and the empty CG chosen so that empty + pilot is at the CG (fuel burn does not move it).
      Base inertias are the targets minus the pilot point mass (8196 slug ft2 in Iyy, Izz).
    - fixed thrust line along the body x axis through the CG; no landing-gear drag.
  Sign conventions (JSBSim's):
    fcs/elevator-cmd-norm + = stick forward = elevons trailing-edge down = nose down;
    fcs/pitch-trim-cmd-norm + = nose down; fcs/aileron-cmd-norm + = roll right (left elevon TED,
    right elevon TEU); fcs/rudder-cmd-norm + = rudder trailing edge left = nose left;
    fcs/elevator-pos-rad = symmetric elevon angle (+ TED); fcs/throttle-cmd-norm 0..1 ->
    fcs/throttle-pos-norm 0..2 (engine augmethod 2: 0.5 cmd = military power, 1.0 = full
    afterburner), as in the F-16.
-->
<fdm_config name="F-106-class tailless delta (ftma surrogate)" version="2.0" release="BETA">
 <fileheader>
  <author> ftma project </author>
  <filecreationdate> 2025-01-01 </filecreationdate>
  <version> 1 </version>
  <description> F-106-class tailless 60-deg delta: public geometry/weight/thrust, textbook derivative build-up, stick-to-elevon control with pitch and yaw dampers. </description>
  <reference refID="USAF DATCOM" author="Hoak et al." title="USAF Stability and Control DATCOM (lift slope, section 4.1.3.2)" date="1978"/>
  <reference refID="NASA TN D-3767" author="Polhamus" title="A concept of the vortex lift of sharp-edge delta wings based on a leading-edge-suction analogy" date="1966"/>
  <reference refID="ISBN 1-56347-281-3" author="Raymer" title="Aircraft Design: A Conceptual Approach (equivalent skin friction, leading-edge suction drag-due-to-lift)" date="1999"/>
 </fileheader>

 <metrics>
  <wingarea unit="FT2"> 697.8 </wingarea>
  <wingspan unit="FT"> 38.29 </wingspan>
  <!-- estimated MAC of the assumed planform (header) -->
  <chord unit="FT"> 23.25 </chord>
  <!-- aerodynamic reference point = CG (30 % MAC): the Cm build-up is about the CG -->
  <location name="AERORP" unit="IN">
   <x> 606.33 </x> <y> 0 </y> <z> 0 </z>
  </location>
  <location name="EYEPOINT" unit="IN">
   <x> 200.00 </x> <y> 0 </y> <z> 30 </z>
  </location>
  <location name="VRP" unit="IN">
   <x> 606.33 </x> <y> 0 </y> <z> 0 </z>
  </location>
 </metrics>

 <mass_balance>
  <!-- targets Ixx 23,000 / Iyy 150,000 / Izz 170,000 slug ft2 (estimate, header) minus the pilot -->
  <ixx unit="SLUG*FT2"> 23000 </ixx>
  <iyy unit="SLUG*FT2"> 141804 </iyy>
  <izz unit="SLUG*FT2"> 161804 </izz>
  <ixy unit="SLUG*FT2"> 0 </ixy>
  <ixz unit="SLUG*FT2"> 0 </ixz>
  <iyz unit="SLUG*FT2"> 0 </iyz>
  <emptywt unit="LBS"> 24420 </emptywt>
  <location name="CG" unit="IN">
   <x> 610.16 </x> <y> 0 </y> <z> 0 </z>
  </location>
  <pointmass name="Pilot">
   <weight unit="LBS"> 230 </weight>
   <location unit="IN"> <x> 200.00 </x> <y> 0 </y> <z> 0 </z> </location>
  </pointmass>
 </mass_balance>

 <!-- Airborne only; JSBSim needs the element. Three retractable gear contacts (positions
      assumed), far from the ground at the task altitudes. -->
 <ground_reactions>
  <contact type="BOGEY" name="NOSE_LG">
   <location unit="IN"> <x> 260 </x> <y> 0 </y> <z> -80 </z> </location>
   <static_friction> 0.8 </static_friction>
   <dynamic_friction> 0.5 </dynamic_friction>
   <rolling_friction> 0.02 </rolling_friction>
   <spring_coeff unit="LBS/FT"> 30000 </spring_coeff>
   <damping_coeff unit="LBS/FT/SEC"> 8000 </damping_coeff>
   <max_steer unit="DEG"> 60 </max_steer>
   <brake_group> NONE </brake_group>
   <retractable> 1 </retractable>
  </contact>
  <contact type="BOGEY" name="LEFT_MLG">
   <location unit="IN"> <x> 650 </x> <y> -90 </y> <z> -80 </z> </location>
   <static_friction> 0.8 </static_friction>
   <dynamic_friction> 0.5 </dynamic_friction>
   <rolling_friction> 0.02 </rolling_friction>
   <spring_coeff unit="LBS/FT"> 70000 </spring_coeff>
   <damping_coeff unit="LBS/FT/SEC"> 15000 </damping_coeff>
   <max_steer unit="DEG"> 0 </max_steer>
   <brake_group> LEFT </brake_group>
   <retractable> 1 </retractable>
  </contact>
  <contact type="BOGEY" name="RIGHT_MLG">
   <location unit="IN"> <x> 650 </x> <y> 90 </y> <z> -80 </z> </location>
   <static_friction> 0.8 </static_friction>
   <dynamic_friction> 0.5 </dynamic_friction>
   <rolling_friction> 0.02 </rolling_friction>
   <spring_coeff unit="LBS/FT"> 70000 </spring_coeff>
   <damping_coeff unit="LBS/FT/SEC"> 15000 </damping_coeff>
   <max_steer unit="DEG"> 0 </max_steer>
   <brake_group> RIGHT </brake_group>
   <retractable> 1 </retractable>
  </contact>
 </ground_reactions>

 <propulsion>
  <engine file="J75-P-17">
   <feed>0</feed>
   <feed>1</feed>
   <thruster file="direct">
    <location unit="IN"> <x> 840 </x> <y> 0 </y> <z> 0 </z> </location>
    <orient unit="DEG"> <roll> 0 </roll> <pitch> 0 </pitch> <yaw> 0 </yaw> </orient>
   </thruster>
  </engine>
  <tank type="FUEL">
   <location unit="IN"> <x> 606.33 </x> <y> 0 </y> <z> 0 </z> </location>
   <capacity unit="LBS"> 4900 </capacity>
   <contents unit="LBS"> 3675 </contents>
  </tank>
  <tank type="FUEL">
   <location unit="IN"> <x> 606.33 </x> <y> 0 </y> <z> 0 </z> </location>
   <capacity unit="LBS"> 4900 </capacity>
   <contents unit="LBS"> 3675 </contents>
  </tank>
 </propulsion>

 <flight_control name="F-106-class conventional controls with pitch and yaw dampers (ftma surrogate)">
  <!--
    Conventional (not fly-by-wire): stick position -> elevon position, plus dampers. Gains are this
    file's own design (not F-106 data):
      symmetric elevon (deg, + TED) = 20 x pitch_trim                                  (static)
                                    + lag20( 15 x stick + 2.9 deg/(rad/s) x washout(q, 2 s) )
      differential elevon (deg, + right roll) = 8 x aileron-cmd-norm (about 155 deg/s at full
        stick at 8,000 ft / M 0.6)
      left elevon = sym + diff, right elevon = sym - diff, each limited to +-25 deg (assumed);
      the aerodynamics use the elevator function (L+R)/2 and the aileron function (L-R)/2.
      rudder (deg, + TE left) = 25 x rudder-cmd-norm + 16 deg/(rad/s) x washout(r, 1 s), +-25 deg.
    lag20 = 20 rad/s first-order hydraulic actuator on the stick and damper path (the trim path is
    static so that JSBSim's and ftma's trims find the same fixed point). The pitch damper adds
    about 0.9 1/s of pitch damping at 8,000 ft / M 0.6 (short period measured with ftma:
    2.9 rad/s, damping 0.61; docs/aircraft.md).
  -->
  <channel name="Pitch">
   <pure_gain name="fcs/f106/pitch-static-deg">
    <input>fcs/pitch-trim-cmd-norm</input>
    <gain>20</gain>
   </pure_gain>
   <washout_filter name="fcs/f106/q-washout">
    <input>velocities/q-aero-rad_sec</input>
    <c1>0.5</c1>
   </washout_filter>
   <fcs_function name="fcs/f106/pitch-dynamic-deg">
    <function>
     <sum>
      <product> <value>15</value> <property>fcs/elevator-cmd-norm</property> </product>
      <product> <value>2.9</value> <property>fcs/f106/q-washout</property> </product>
     </sum>
    </function>
   </fcs_function>
   <lag_filter name="fcs/f106/pitch-actuator-deg">
    <input>fcs/f106/pitch-dynamic-deg</input>
    <c1>20</c1>
   </lag_filter>
   <summer name="fcs/f106/elevon-sym-cmd-deg">
    <input>fcs/f106/pitch-static-deg</input>
    <input>fcs/f106/pitch-actuator-deg</input>
   </summer>
  </channel>
  <channel name="Roll">
   <pure_gain name="fcs/f106/elevon-diff-cmd-deg">
    <input>fcs/aileron-cmd-norm</input>
    <gain>8</gain>
    <clipto> <min>-8</min> <max>8</max> </clipto>
   </pure_gain>
  </channel>
  <channel name="Elevons">
   <summer name="fcs/f106/left-elevon-deg">
    <input>fcs/f106/elevon-sym-cmd-deg</input>
    <input>fcs/f106/elevon-diff-cmd-deg</input>
    <clipto> <min>-25</min> <max>25</max> </clipto>
   </summer>
   <summer name="fcs/f106/right-elevon-deg">
    <input>fcs/f106/elevon-sym-cmd-deg</input>
    <input>-fcs/f106/elevon-diff-cmd-deg</input>
    <clipto> <min>-25</min> <max>25</max> </clipto>
   </summer>
   <fcs_function name="fcs/f106/elevon-sym-rad">
    <function>
     <product> <value>0.008726646</value>
      <sum> <property>fcs/f106/left-elevon-deg</property> <property>fcs/f106/right-elevon-deg</property> </sum>
     </product>
    </function>
   </fcs_function>
   <fcs_function name="fcs/f106/elevon-diff-rad">
    <function>
     <product> <value>0.008726646</value>
      <difference> <property>fcs/f106/left-elevon-deg</property> <property>fcs/f106/right-elevon-deg</property> </difference>
     </product>
    </function>
   </fcs_function>
   <pure_gain name="fcs/f106/elevator-pos">
    <input>fcs/f106/elevon-sym-rad</input>
    <gain>1.0</gain>
    <output>fcs/elevator-pos-rad</output>
   </pure_gain>
  </channel>
  <channel name="Yaw">
   <washout_filter name="fcs/f106/r-washout">
    <input>velocities/r-aero-rad_sec</input>
    <c1>1.0</c1>
   </washout_filter>
   <fcs_function name="fcs/f106/rudder-rad">
    <function>
     <product> <value>0.01745329</value>
      <sum>
       <product> <value>25</value> <property>fcs/rudder-cmd-norm</property> </product>
       <product> <value>16.0</value> <property>fcs/f106/r-washout</property> </product>
      </sum>
     </product>
    </function>
    <clipto> <min>-0.4363</min> <max>0.4363</max> </clipto>
   </fcs_function>
  </channel>
  <channel name="Throttle">
   <pure_gain name="fcs/f106/throttle">
    <input>fcs/throttle-cmd-norm</input>
    <gain>2</gain>
    <clipto> <min>0</min> <max>2</max> </clipto>
    <output>fcs/throttle-pos-norm</output>
   </pure_gain>
  </channel>
 </flight_control>

 <!--
   AERODYNAMICS: derivative build-up, every number an ESTIMATE (no F-106 data were available).
   Angles in the build-up are in radians unless a table says deg.
     CL  = CL_basic(alpha, M) + CL_de(M) de + CL_q cbar/2V q
           CL_basic = CL_0.6(alpha) x r(M), where
           CL_0.6(alpha) = Kp sin(a) cos^2(a) + Kv cos(a) sin^2(a) f(a) (Polhamus leading-edge-suction
             analogy, NASA TN D-3767), Kp = 2.547/rad = DATCOM lift slope of the assumed planform at
             M 0.6 (A = 2.10, tan(sweep at half chord) = 0.866), Kv = 1.5 (reduced from the sharp-edge
             value of about pi because the F-106's rounded, conically cambered leading edge delays the
             vortex; assumed), f = 1 up to 15 deg, falling linearly to 0.3 at 35 deg (vortex
             breakdown, assumed); beyond 35 deg hand-faired to zero at 90 deg (odd in alpha);
           r(M) = DATCOM lift slope at M over that at M 0.6 (subsonic), supersonic values estimated;
           CL_de = 0.75/rad subsonic (full-span trailing-edge elevons, flap-effectiveness estimate),
           CL_q = 1.5 (estimate).
     CD  = CD0(M) + K(M) CL^2 + dCD_hi(alpha)
           CD0 = 0.0110 subsonic: equivalent skin friction Cfe 0.0035 x S_wet/S 3.2 (Raymer method,
             wetted area estimated from the three-view), wave-drag rise from M 0.85 (area-ruled
             fuselage), peak 0.029 at M 1.05 (estimate);
           K = 0.27 subsonic = s/(pi A) + (1-s)/CL_alpha with leading-edge suction s = 0.5 (Raymer),
             rising toward 1/CL_alpha (no suction) supersonic;
           dCD_hi = max(0, CL tan(alpha) - K CL^2) faded in from 8 to 20 deg: the drag of a delta with
             no leading-edge suction at high alpha.
     CY  = CY_beta beta + CY_dr dr + b/2V CY_r r;  CY_beta = -0.65/rad (fuselage + fin), CY_dr = 0.12/rad,
           CY_r = 0.35 (estimates).
     Cl  = Cl_beta(alpha) beta + Cl_da(M) da + Cl_dr dr + b/2V (Cl_p p + Cl_r(alpha) r);
           Cl_beta(alpha): sweep dihedral effect growing with lift plus a small fin term (estimate);
           Cl_da = 0.13/rad: differential elevons, lift 0.375/rad per side acting at 38 % semispan
             (strip estimate); Cl_dr = 0.02/rad; Cl_p = -0.22 (slender-wing value pi A/32 = 0.206
             plus a fin increment); Cl_r(alpha) about CL/4 (estimate).
     Cm  = Cm0 - SM(M) CL_basic + Cm_de(M) de + Cm_q cbar/2V q + dCm_hi(alpha)     (about the CG)
           Cm0 = -0.01 (assumed, conical camber); SM = static margin, 0.05 MAC subsonic, the
           aerodynamic centre moving aft to about 0.16 MAC supersonic (typical delta behaviour,
           estimate); Cm_de = -0.42/rad (elevon lift acting 0.56 MAC behind the CG, estimate);
           Cm_q = -1.8 (tailless delta, includes the alpha-dot contribution; estimate);
           dCm_hi(alpha): beyond 20 deg the centre of pressure moves aft toward the planform
             centroid (2/3 of the root chord from the apex, about 0.22 MAC behind the CG at 90 deg,
             where CN is about 1.8): zero to 20 deg, -0.10 at 40, -0.40 at 90 deg (estimate; odd in
             alpha). It gives the nose-down recovery moment a delta has at very high alpha.
     Cn  = Cn_beta(alpha) beta + Cn_da da + Cn_dr dr + b/2V (Cn_p(alpha) p + Cn_r r);
           Cn_beta = 0.14/rad at low alpha (large single fin; estimate), falling at high alpha as the
           fin is blanketed (negative beyond 35 deg, so the aircraft departs there; F-106s were
           known for flat spins); Cn_da = -0.012/rad (adverse), Cn_dr = -0.065/rad,
           Cn_r = -0.28, Cn_p(alpha) about -CL/8 (estimates).
 -->
 <aerodynamics>
  <function name="aero/f106/cl-basic">
   <description>CL_basic(alpha, M) = CL_0.6(alpha) x r(M)</description>
   <product>
    <table name="CL_06_polhamus_estimate">
     <independentVar lookup="row">aero/alpha-deg</independentVar>
     <tableData>
       -90.00    0.0000
       -60.00   -0.7500
       -50.00   -0.9500
       -40.00   -1.0500
       -30.00   -1.1093
       -20.00   -0.9052
       -15.00   -0.7120
       -10.00   -0.4734
        -5.00   -0.2316
         0.00    0.0000
         5.00    0.2316
        10.00    0.4734
        15.00    0.7120
        20.00    0.9052
        25.00    1.0419
        30.00    1.1093
        35.00    1.1014
        40.00    1.0500
        50.00    0.9500
        60.00    0.7500
        90.00    0.0000
     </tableData>
    </table>
    <table name="r_M_datcom_lift_slope_ratio">
     <independentVar lookup="row">velocities/mach</independentVar>
     <tableData>
         0.00     0.956
         0.30     0.966
         0.60     1.000
         0.80     1.040
         0.90     1.068
         0.95     1.084
         1.00     1.100
         1.20     1.000
         1.50     0.880
         2.00     0.750
     </tableData>
    </table>
   </product>
  </function>
  <function name="aero/f106/cl">
   <description>total CL</description>
   <sum>
    <property>aero/f106/cl-basic</property>
    <product>
     <property>fcs/f106/elevon-sym-rad</property>
     <table name="CL_de_estimate">
      <independentVar lookup="row">velocities/mach</independentVar>
      <tableData>
          0.00     0.750
          0.90     0.750
          1.00     0.700
          1.20     0.550
          1.50     0.450
          2.00     0.350
      </tableData>
     </table>
    </product>
    <product> <value>1.5</value> <property>aero/ci2vel</property> <property>velocities/q-aero-rad_sec</property> </product>
   </sum>
  </function>

  <axis name="LIFT">
   <function name="aero/f106/lift-lbs">
    <product>
     <property>aero/qbar-psf</property>
     <property>metrics/Sw-sqft</property>
     <property>aero/f106/cl</property>
    </product>
   </function>
  </axis>

  <axis name="DRAG">
   <function name="aero/f106/drag-lbs">
    <product>
     <property>aero/qbar-psf</property>
     <property>metrics/Sw-sqft</property>
     <sum>
      <table name="CD0_estimate">
       <independentVar lookup="row">velocities/mach</independentVar>
       <tableData>
           0.00    0.0110
           0.80    0.0110
           0.85    0.0114
           0.90    0.0125
           0.95    0.0170
           1.00    0.0250
           1.05    0.0290
           1.20    0.0285
           1.50    0.0265
           2.00    0.0235
       </tableData>
      </table>
      <product>
       <table name="K_induced_estimate">
        <independentVar lookup="row">velocities/mach</independentVar>
        <tableData>
            0.00     0.270
            0.80     0.270
            0.90     0.280
            1.00     0.320
            1.20     0.390
            1.50     0.450
            2.00     0.520
        </tableData>
       </table>
       <property>aero/f106/cl</property>
       <property>aero/f106/cl</property>
      </product>
      <table name="dCD_high_alpha_no_suction">
       <independentVar lookup="row">aero/alpha-deg</independentVar>
       <tableData>
         -90.00     1.800
         -60.00     1.147
         -50.00     0.888
         -40.00     0.583
         -35.00     0.444
         -30.00     0.308
         -25.00     0.193
         -20.00     0.108
         -15.00     0.031
         -10.00     0.004
          -8.00     0.000
           0.00     0.000
           8.00     0.000
          10.00     0.004
          15.00     0.031
          20.00     0.108
          25.00     0.193
          30.00     0.308
          35.00     0.444
          40.00     0.583
          50.00     0.888
          60.00     1.147
          90.00     1.800
       </tableData>
      </table>
     </sum>
    </product>
   </function>
  </axis>

  <axis name="SIDE">
   <function name="aero/f106/side-lbs">
    <product>
     <property>aero/qbar-psf</property>
     <property>metrics/Sw-sqft</property>
     <sum>
      <product> <value>-0.65</value> <property>aero/beta-rad</property> </product>
      <product> <value>0.12</value> <property>fcs/f106/rudder-rad</property> </product>
      <product> <value>0.35</value> <property>aero/bi2vel</property> <property>velocities/r-aero-rad_sec</property> </product>
     </sum>
    </product>
   </function>
  </axis>

  <axis name="ROLL">
   <function name="aero/f106/roll-lbsft">
    <product>
     <property>aero/qbar-psf</property>
     <property>metrics/Sw-sqft</property>
     <property>metrics/bw-ft</property>
     <sum>
      <product>
       <property>aero/beta-rad</property>
       <table name="Cl_beta_estimate">
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <tableData>
          -10.00     0.020
            0.00    -0.020
            5.00    -0.060
           10.00    -0.100
           15.00    -0.140
           20.00    -0.170
           30.00    -0.200
           40.00    -0.180
           60.00    -0.120
        </tableData>
       </table>
      </product>
      <product>
       <property>fcs/f106/elevon-diff-rad</property>
       <table name="Cl_da_estimate">
        <independentVar lookup="row">velocities/mach</independentVar>
        <tableData>
            0.00     0.130
            0.90     0.130
            1.00     0.120
            1.20     0.100
            1.50     0.080
            2.00     0.060
        </tableData>
       </table>
      </product>
      <product> <value>0.02</value> <property>fcs/f106/rudder-rad</property> </product>
      <product>
       <property>aero/bi2vel</property>
       <sum>
        <product> <value>-0.22</value> <property>velocities/p-aero-rad_sec</property> </product>
        <product>
         <property>velocities/r-aero-rad_sec</property>
         <table name="Cl_r_estimate">
          <independentVar lookup="row">aero/alpha-deg</independentVar>
          <tableData>
            -10.00     0.000
              0.00     0.030
             10.00     0.150
             20.00     0.250
             30.00     0.250
             60.00     0.150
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
   <function name="aero/f106/pitch-lbsft">
    <product>
     <property>aero/qbar-psf</property>
     <property>metrics/Sw-sqft</property>
     <property>metrics/cbarw-ft</property>
     <sum>
      <value>-0.01</value>
      <product>
       <value>-1</value>
       <table name="static_margin_estimate">
        <independentVar lookup="row">velocities/mach</independentVar>
        <tableData>
            0.00     0.050
            0.80     0.050
            0.90     0.060
            1.00     0.090
            1.20     0.140
            1.50     0.160
            2.00     0.150
        </tableData>
       </table>
       <property>aero/f106/cl-basic</property>
      </product>
      <product>
       <property>fcs/f106/elevon-sym-rad</property>
       <table name="Cm_de_estimate">
        <independentVar lookup="row">velocities/mach</independentVar>
        <tableData>
            0.00    -0.420
            0.80    -0.420
            0.90    -0.410
            1.00    -0.380
            1.20    -0.300
            1.50    -0.240
            2.00    -0.180
        </tableData>
       </table>
      </product>
      <product> <value>-1.8</value> <property>aero/ci2vel</property> <property>velocities/q-aero-rad_sec</property> </product>
      <table name="dCm_high_alpha_cp_shift_estimate">
       <independentVar lookup="row">aero/alpha-deg</independentVar>
       <tableData>
         -90.00     0.400
         -75.00     0.340
         -60.00     0.260
         -50.00     0.180
         -40.00     0.100
         -30.00     0.030
         -20.00     0.000
          20.00     0.000
          30.00    -0.030
          40.00    -0.100
          50.00    -0.180
          60.00    -0.260
          75.00    -0.340
          90.00    -0.400
       </tableData>
      </table>
     </sum>
    </product>
   </function>
  </axis>

  <axis name="YAW">
   <function name="aero/f106/yaw-lbsft">
    <product>
     <property>aero/qbar-psf</property>
     <property>metrics/Sw-sqft</property>
     <property>metrics/bw-ft</property>
     <sum>
      <product>
       <property>aero/beta-rad</property>
       <table name="Cn_beta_estimate">
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <tableData>
          -10.00     0.140
           10.00     0.140
           15.00     0.120
           20.00     0.090
           25.00     0.050
           30.00     0.020
           40.00    -0.020
           60.00    -0.040
        </tableData>
       </table>
      </product>
      <product> <value>-0.012</value> <property>fcs/f106/elevon-diff-rad</property> </product>
      <product> <value>-0.065</value> <property>fcs/f106/rudder-rad</property> </product>
      <product>
       <property>aero/bi2vel</property>
       <sum>
        <product>
         <property>velocities/p-aero-rad_sec</property>
         <table name="Cn_p_estimate">
          <independentVar lookup="row">aero/alpha-deg</independentVar>
          <tableData>
            -10.00     0.030
              0.00     0.000
             10.00    -0.050
             20.00    -0.080
             30.00    -0.060
             60.00     0.000
          </tableData>
         </table>
        </product>
        <product> <value>-0.28</value> <property>velocities/r-aero-rad_sec</property> </product>
       </sum>
      </product>
     </sum>
    </product>
   </function>
  </axis>
 </aerodynamics>
</fdm_config>
