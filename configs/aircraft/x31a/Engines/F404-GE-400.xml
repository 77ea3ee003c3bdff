<?xml version="1.0"?>
<!--
  F404-GE-400-class afterburning turbofan for the X-31A-class stand-in.
  Written for ftma (not derived from any JSBSim engine file).
  Ratings (public): F404-GE-400 about 10,700 lbf dry (47.6 kN) and 16,000 lbf with afterburner
  (71.2 kN): see shared/reference/aircraft-data.md section 1.
  Assumed (not data): bypass ratio 0.34 (F404 published value, used here only for JSBSim's spool
  rate 90/(BPR+3) %/s), TSFC 0.81 lb/lbf/h dry and 1.74 with afterburner (order of magnitude of
  published F404 figures; they only set the fuel burn), idle N1/N2 30/60 %.
  The three thrust tables below are NOT JSBSim data. They are the public Stevens &amp; Lewis
  F-16 (F100-class) thrust tables from NASA's DAVE-ML check-case package
  (shared/data/nesc-f16/F16_prop.dml: T_IDLE, T_MIL, T_MAX as functions of Mach 0-1.0 and
  altitude 0-50,000 ft; NASA/TM-2015-218675, after Stevens &amp; Lewis, Aircraft Control and
  Simulation, 2nd ed., 2003), re-normalised for JSBSim's FGTurbine model:
    JSBSim computes  idle = milthrust * IdleThrust(M,h)
                     dry  = idle + (milthrust - idle) * MilThrust(M,h) * N2norm^2
                     AB   = dry + (maxthrust * AugThrust(M,h) - dry) * (throttle-pos - 1)  [augmethod 2]
    so that the tables reproduce the S&amp;L thrust SHAPE (lapse with Mach and altitude) scaled to
    this engine's sea-level static ratings we set
      IdleThrust(M,h) = T_IDLE(M,h) / 12680                      (12680 lbf = S&amp;L SL static MIL)
      MilThrust(M,h)  = (T_MIL - T_IDLE) / (12680 - T_IDLE)      (full dry = milthrust*T_MIL/12680)
      AugThrust(M,h)  = T_MAX(M,h) / 20000                       (20000 lbf = S&amp;L SL static MAX)
  Breakpoints are the S&amp;L ones (Mach 0..1.0, altitude 0..50,000 ft); JSBSim and ftma hold the end
  values beyond them (no extrapolation), so thrust above Mach 1.0 is the Mach 1.0 value (an
  assumption: the task flies at Mach 0.6-0.65). The S&amp;L tables are in standard-day altitude; they
  are looked up with atmosphere/density-altitude, which equals it on a standard day. At 50,000 ft
  S&amp;L give T_MIL below T_IDLE at Mach 0-0.2; MilThrust is floored at 0 there.
-->
<turbine_engine name="F404-class">
  <milthrust unit="LBS"> 10700.0 </milthrust>
  <maxthrust unit="LBS"> 16000.0 </maxthrust>
  <bypassratio> 0.34 </bypassratio>
  <tsfc> 0.81 </tsfc>
  <atsfc> 1.74 </atsfc>
  <idlen1> 30.0 </idlen1>
  <idlen2> 60.0 </idlen2>
  <maxn1> 100.0 </maxn1>
  <maxn2> 100.0 </maxn2>
  <augmented> 1 </augmented>
  <!-- augmethod 2: fcs/throttle-pos-norm 0..1 is idle..MIL, 1..2 blends MIL to full afterburner.
       The aircraft FCS maps fcs/throttle-cmd-norm 0..1 to throttle-pos-norm 0..2. -->
  <augmethod> 2 </augmethod>
  <injected> 0 </injected>
  <function name="IdleThrust">
   <description>T_IDLE/12680, S&amp;L F-16 table from F16_prop.dml (rows Mach, columns altitude ft)</description>
   <table>
    <independentVar lookup="row">velocities/mach</independentVar>
    <independentVar lookup="column">atmosphere/density-altitude</independentVar>
    <tableData>
                 0.00 10000.00 20000.00 30000.00 40000.00 50000.00
        0.00   0.0836   0.0528   0.0694   0.0899   0.1183   0.1467
        0.20   0.0501   0.0335   0.0544   0.0797   0.1049   0.1341
        0.40   0.0047   0.0020   0.0272   0.0595   0.0891   0.1203
        0.60  -0.0804  -0.0560  -0.0237   0.0276   0.0718   0.1073
        0.80  -0.2129  -0.1498  -0.1025  -0.0195   0.0473   0.0868
        1.00  -0.2839  -0.1104  -0.0469  -0.0270  -0.0158   0.0552
    </tableData>
   </table>
  </function>
  <function name="MilThrust">
   <description>(T_MIL-T_IDLE)/(12680-T_IDLE), S&amp;L F-16 table from F16_prop.dml (rows Mach, columns altitude ft)</description>
   <table>
    <independentVar lookup="row">velocities/mach</independentVar>
    <independentVar lookup="column">atmosphere/density-altitude</independentVar>
    <tableData>
                 0.00 10000.00 20000.00 30000.00 40000.00 50000.00
        0.00   1.0000   0.7061   0.4508   0.2435   0.0850   0.0000
        0.20   1.0000   0.7120   0.4690   0.2596   0.1004   0.0000
        0.40   0.9945   0.7339   0.5079   0.2964   0.1273   0.0031
        0.60   0.9971   0.7878   0.5693   0.3496   0.1640   0.0265
        0.80   0.9811   0.8283   0.6474   0.4306   0.2194   0.0717
        1.00   0.9386   0.7989   0.6512   0.4947   0.3106   0.1344
    </tableData>
   </table>
  </function>
  <function name="AugThrust">
   <description>T_MAX/20000, S&amp;L F-16 table from F16_prop.dml (rows Mach, columns altitude ft)</description>
   <table>
    <independentVar lookup="row">velocities/mach</independentVar>
    <independentVar lookup="column">atmosphere/density-altitude</independentVar>
    <tableData>
                 0.00 10000.00 20000.00 30000.00 40000.00 50000.00
        0.00   1.0000   0.7500   0.5400   0.3500   0.2000   0.1250
        0.20   1.0710   0.7850   0.5613   0.3661   0.2218   0.1300
        0.40   1.1350   0.8430   0.6125   0.4077   0.2500   0.1417
        0.60   1.2120   0.9455   0.6880   0.4642   0.2850   0.1608
        0.80   1.4035   1.0537   0.7987   0.5557   0.3430   0.1975
        1.00   1.4443   1.1660   0.9150   0.6742   0.4321   0.2529
    </tableData>
   </table>
  </function>
</turbine_engine>
